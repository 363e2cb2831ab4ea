// Fitting one split voxel of level L+1 from a 6x6x6 window of level-L voxels (SPEC §4):
// its 2x2x2 children plus a two-voxel apron on each side, weights 1 inside, 1/2 on the first
// ring and 1/4 on the second. A child that is itself split contributes two weighted samples:
// (F, its F volume fraction, the F part's centroid) and likewise B.
#pragma once

#include <cstdint>

#include "octree/split_voxel.h"

namespace svr {

constexpr int kFitWindow = 6;
constexpr int kFitWindowVoxels = kFitWindow * kFitWindow * kFitWindow;

// window[(k * 6 + j) * 6 + i]: level-L voxels around the parent; the parent's children are
// i, j, k in {2, 3}. Voxels past the volume border are clamped copies (the caller does that).
struct FitWindow {
    SplitVoxel voxels[kFitWindowVoxels];
};

struct FitParams {
    bool label = false;
    // Scalar: below this separation of the two-means centres the voxel is uniform
    // (10 for 8-bit data in the source; scaled by the stored range for 16-bit).
    float threshold = 10.f;
    // Label: uniform when the second label has less than this fraction of the weight.
    float minorLabelFraction = 0.05f;
};

// The parent of 8 children that are all uniform and agree (one label; values less than the
// threshold apart) holds no interface, whatever the wider window shows: it is uniform, with the
// children's label or their rounded mean, and `out` is set. False when the fit is needed.
// children[c] is child (c & 1, (c >> 1) & 1, c >> 2). Measured: fitting such windows put planes
// across cube corners, which misclassified more level-0 voxels (AAL atlas level 1: 0.63 %
// against 0.54 % without them) at no gain in scalar RMSE, and took half of the fit's time.
bool uniformFootprint(const SplitVoxel children[8], const FitParams& params, SplitVoxel& out);

// Fits the parent voxel: uniformFootprint first, then the window. Scalar: two-means, least-squares gradient normal, offset by minimum
// squared error, F/B side means; labels: the two heaviest labels, Fisher direction, offset by
// least misclassified weight; labels are never averaged (F and B are labels of the window).
// Degenerate cases (no separation, zero gradient, plane missing the cube) give a uniform voxel.
SplitVoxel fitSplitVoxel(const FitWindow& window, const FitParams& params);

// Geometry of one split voxel, used for its samples at the next level and by tests: the volume
// fraction of the unit cube on the F side (dot(n, p - c) > d) and the centroids of both parts,
// relative to the voxel centre, in the voxel's units.
struct SplitParts {
    float frontFraction = 1.f;
    Vec3 frontCentroid;
    Vec3 backCentroid;
};
SplitParts splitParts(const SplitVoxel& voxel);

} // namespace svr
