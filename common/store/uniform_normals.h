// Shading normals for the uniform voxels of a split brick. A uniform voxel has one value and no
// plane, so on its own it can only be drawn with ambient light, and at full resolution (level 0,
// where every voxel is uniform) the whole picture would be unlit. The store gives each uniform
// voxel the gradient of its level instead: central differences of nearest's values on the same
// level, the one-voxel apron taken from the neighbouring bricks (nearestWithApron), so the
// differences are right across brick borders. The normal goes into the plane word, which a
// uniform voxel leaves unused (it is 0 on disk), octahedral with 16 bits a coordinate
// (encodeUniformNormal, split_voxel.h), never 0. Plane 0 still means "no normal" (the gradient
// vanished), drawn with ambient light as before. Split voxels keep their
// plane's normal. No byte is added on disk or in memory; the cost is reading the neighbouring
// nearest bricks when a split brick is loaded.
#pragma once

#include "octree/brick.h"

namespace svr::store {

// Fills the plane of every uniform voxel of `split` (a non-uniform split brick) from `values`,
// the nearest brick of the same key with a one-voxel apron (nearestWithApron). The gradient is
// in the level's index space, as split planes are.
void addUniformNormals(Brick& split, const Brick& values);

} // namespace svr::store
