// The split fit's constant window geometry (private to split_fit*.cpp): the 216 children of a
// 6x6x6 window in 2x2x2 blocks, one block per vector of eight lanes, with positions, weights and
// block centres. One baseline-compiled instance serves both builds of the fit.
#pragma once

#include "builder/split_fit.h"

namespace svr {
namespace fitgrid {

constexpr int kFitBlockLanes = 8;
constexpr int kBlocks = 27;     // 3x3x3 blocks of 2x2x2 children
constexpr int kBlockSlots = 32; // kBlocks padded to whole vectors
constexpr int kFootBlock = 13;  // the block of children i, j, k in {2, 3}
constexpr float kChildSide = 0.5f;
static_assert(kFitWindowVoxels == kBlocks * kFitBlockLanes, "the blocks tile the window");

// Sample s = 8 * block + lane, lane = di + 2 dj + 4 dk, block = bi + 3 bj + 9 bk; the child is
// (2 bi + di, 2 bj + dj, 2 bk + dk), at ((i - 2.5) / 2, ...) in the parent's units.
struct FitGrid {
    alignas(32) float x[kFitWindowVoxels];
    alignas(32) float y[kFitWindowVoxels];
    alignas(32) float z[kFitWindowVoxels];
    alignas(32) float w[kFitWindowVoxels];
    alignas(32) float cell[kFitWindowVoxels]; // 1: every sample is a whole child
    alignas(32) float foot[kFitWindowVoxels]; // 1 in the footprint block
    short voxel[kFitWindowVoxels];            // index into FitWindow::voxels
    // Block centres, padded to whole vectors with NaN centres that are never near a plane.
    alignas(32) float blockX[kBlockSlots];
    alignas(32) float blockY[kBlockSlots];
    alignas(32) float blockZ[kBlockSlots];
    float secondMoment = 0.f; // sum w x^2, the same on every axis; the cross terms vanish
    float totalWeight = 0.f;  // sum w, in the lane order of the vector passes

    FitGrid();
};

extern const FitGrid kFitGrid;

} // namespace fitgrid
} // namespace svr
