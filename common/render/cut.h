// The octree cut of one frame (host side) and the flat node array the per-pixel core walks.
//
// From the root, a node (a brick of level L) is accepted as a LEAF when its voxel, 2^L level-0
// voxels of the largest spacing in mm, projects to at most tau pixels at the point of the
// node's box nearest to the eye (constant for orthographic views); otherwise it is refined into
// its existing children. Nodes are dropped when their [min, max] value range has no opacity
// under the TF (TransferFunction::anyOpaque), when they lie outside the clip box, or when they
// lie outside the view frustum. Children split their parent at one point, so the accepted
// leaves partition the (clipped) volume: no cracks, no double counting, at any tau.
//
// A leaf reads its data from its own brick or, when that one is not available (a GPU pool that
// has not uploaded it yet), from its nearest available ANCESTOR: the DDA then runs in the
// ancestor's voxel grid clipped to the leaf's box, and the frame is not final. Uniform bricks
// (NodeInfo uniform) need no payload: the leaf is one constant segment.
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include "core/vec.h"
#include "render/cut_node.h"
#include "octree/brick_provider.h"
#include "render/camera.h"
#include "render/geometry.h"
#include "render/transfer_function.h"

namespace svr {

using BrickAvailable = std::function<bool(const BrickKey&)>;

struct CutParams {
    Method method = Method::Split;
    float tolerance = 8.f;
    Box clip;                   // level-0 index space; intersected with the volume
    bool skipEmpty = true;      // false only for tests that compare against no skipping
    BrickAvailable available;   // empty: every brick is available (the CPU backend)
};

struct Cut {
    std::vector<CutNode> nodes;     // nodes[0] is the root; empty when nothing is visible
    std::vector<BrickKey> slots;    // slot -> the brick whose payload the leaf needs
    std::vector<std::int64_t> levelHistogram; // leaves per data level
    std::int64_t leaves = 0;
    std::int64_t uniformLeaves = 0;
    std::int64_t missing = 0;       // leaves drawn from an ancestor (or not at all)
};

// The stored value range of the data: min and max over the level-0 node summaries of
// `method` (coarse split voxels need not reach the extremes, so the root's range is not it).
// One index lookup per level-0 brick; callers cache it per dataset.
struct ValueRange {
    std::uint16_t lo = 0, hi = 0;
    bool any = false;
};
ValueRange storedValueRange(const BrickProvider& provider, Method method);

Cut buildCut(const BrickProvider& provider, const TransferFunction& tf, const Camera& camera,
             const CutParams& params);

} // namespace svr
