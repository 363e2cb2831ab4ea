// Linear level 0 is not stored: it is nearest level 0 (the source values) with the one-voxel
// apron that seamless trilinear sampling needs, taken from the neighbouring bricks. Storing it
// was a second full copy of the volume (about 45 % of a dataset and a fifth of the build's CPU).
// Its node index is stored (the exact ranges, apron included, which the builder computes from
// its slices), so empty-space skipping is as precise as with stored bricks.
#pragma once

#include <functional>

#include "octree/brick.h"
#include "octree/level_geometry.h"

namespace svr::store {

// Nearest brick `key` (any level) with a one-voxel apron taken from its neighbours on the same
// level; `nearestAt` returns the nearest brick of a key. The brick and its existing neighbours
// are read (the apron touches every one of them); at the volume's border the apron repeats the
// border voxels, as Brick's clamp convention says. A neighbour `nearestAt` returns null for
// (absent or unreadable) lends nothing: then the whole apron repeats the brick's own border, as
// at the volume's. Uniform exactly when all its voxels, apron included, are equal. The result
// keeps the key's method and level (Nearest).
Brick nearestWithApron(const LevelGeometry& geometry, const BrickKey& key,
                       const std::function<BrickPtr(const BrickKey&)>& nearestAt);

// Linear level-0 brick `key`: nearestWithApron of nearest level 0, as method Linear.
Brick linearFromNearest(const LevelGeometry& geometry, const BrickKey& key,
                        const std::function<BrickPtr(const BrickKey&)>& nearestAt);

} // namespace svr::store
