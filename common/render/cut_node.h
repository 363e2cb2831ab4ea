// One node of the flattened octree cut (cut.h builds it): trivially copyable, the same bytes on
// the host and in device memory, walked by the per-pixel core (ray_caster.h).
#pragma once

#include <cstdint>

#include "core/vec.h"

namespace svr {

// One node of the flattened cut: trivially copyable, the same bytes on host and device.
struct CutNode {
    Vec3 lo, hi;              // box in level-0 index space, clipped to volume and clip box
    std::int32_t child[8];    // internal: child (i + 2j + 4k) or -1; unused in leaves
    std::int32_t slot;        // leaf: brick slot in the frame's tables; -1: uniform leaf
    std::uint16_t uniformValue; // uniform leaf: its stored value
    std::uint8_t leaf;        // 1 for a leaf
    std::uint8_t level;       // leaf: level of the grid its data lives in
    Vec3 gridOrigin;          // leaf: level-0 index of its data brick's voxel (0,0,0) corner
    float cellSize;           // leaf: 2^level, the data voxel's side in level-0 voxels
};

} // namespace svr
