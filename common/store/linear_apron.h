// Linear level 0 is not stored: it is nearest level 0 (the source values) with the one-voxel
// apron that seamless trilinear sampling needs, taken from the neighbouring bricks. Storing it
// was a second full copy of the volume (about 45 % of a dataset and a fifth of the build's CPU).
#pragma once

#include <functional>
#include <vector>

#include "octree/brick.h"
#include "octree/level_geometry.h"

namespace svr::store {

// Node summaries of linear level 0 from nearest level 0's (brick order, x fastest): the range
// of a brick and its 26 neighbours, which bounds every value of the brick and its apron (a
// superset of the exact range, so empty-space skipping stays safe). Uniform only when the
// whole neighbourhood is one value, so a uniform node is exactly a uniform brick.
std::vector<NodeInfo> linearLevelZeroNodes(const LevelGeometry& geometry,
                                           const std::vector<NodeInfo>& nearest);

// Linear level-0 brick `key` assembled from nearest level-0 bricks; `nearestAt` returns the
// nearest brick at level-0 brick coordinates (only those apronSources names are asked for).
// The brick and its existing neighbours are read (the apron touches every one of them); at the
// volume's border the apron repeats the brick's own border voxels, as the clamp convention of
// Brick says. The result is uniform exactly when all of them are uniform with one value, which
// is when linearLevelZeroNodes calls the node uniform.
Brick linearFromNearest(const LevelGeometry& geometry, const BrickKey& key,
                        const std::function<BrickPtr(const BrickKey&)>& nearestAt);

} // namespace svr::store
