// A decoded brick as the renderer and the builder see it, and the per-brick summary (NodeInfo)
// the renderer uses to choose the octree cut and skip empty space without touching payloads.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "octree/brick_key.h"
#include "octree/level_geometry.h"
#include "octree/split_voxel.h"

namespace svr {

// Per-brick summary. Kept for every brick of every level and method in the dataset's node
// index, so a cut and its empty-space test never read a payload.
struct NodeInfo {
    std::uint16_t minValue = 0;  // over every value the brick's voxels can produce (F, B,
    std::uint16_t maxValue = 0;  // and for linear the apron too)
    std::uint8_t flags = 0;      // kNodeExists | kNodeUniform
    std::uint8_t splitPercent = 0; // split voxels in the brick, 0..100
    // The range over this brick and every brick below it. A coarse brick's own range can miss
    // a thin feature that averaging or a median took away; only the subtree range says whether
    // anything below is visible. Not stored: providers derive it (fillSubtreeRanges). The
    // default claims every value, so a provider that does not fill it never hides a subtree.
    std::uint16_t subtreeMin = 0;
    std::uint16_t subtreeMax = 0xffff;
    bool exists() const { return flags & kNodeExists; }
    bool uniform() const { return flags & kNodeUniform; }
    static constexpr std::uint8_t kNodeExists = 1;
    static constexpr std::uint8_t kNodeUniform = 2;
};

struct Brick {
    BrickKey key;
    int edge = 32;  // core voxels per side
    int apron = 0;  // 1 for linear bricks (seamless trilinear sampling), 0 otherwise
    bool uniform = false;         // every voxel is `uniformValue`; the arrays below are empty
    std::uint16_t uniformValue = 0;
    std::uint16_t minValue = 0, maxValue = 0;
    // Voxels in x-fastest order over stride^3, stride = edge + 2 * apron; voxel (i,j,k) of the
    // core is at ((k + apron) * stride + (j + apron)) * stride + (i + apron). Voxels past the
    // volume's end repeat the last voxel inside it (clamp).
    std::vector<SplitVoxel> split;     // method Split
    std::vector<std::uint16_t> values; // methods Nearest and Linear

    int stride() const { return edge + 2 * apron; }
    std::size_t voxelCount() const { return std::size_t(stride()) * stride() * stride(); }
    std::size_t payloadBytes() const {
        return split.size() * sizeof(SplitVoxel) + values.size() * sizeof(std::uint16_t);
    }
};

using BrickPtr = std::shared_ptr<const Brick>;

// Fills subtreeMin/subtreeMax of one method's nodes, bottom-up. levels[L] holds level L's
// nodes in brick order (x fastest), as LevelGeometry::bricks[L] lays them out.
void fillSubtreeRanges(const LevelGeometry& geometry, std::vector<NodeInfo>* levels);

} // namespace svr
