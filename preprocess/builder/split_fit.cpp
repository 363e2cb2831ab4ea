// fitSplitVoxel and splitParts (split_fit.h). The fit itself is split_fit_kernel.h, compiled
// here for baseline x86-64 and in split_fit_avx2.cpp for AVX2; the choice is made once, from
// the CPU, and does not change results (the two builds return the same bits).
#define SVR_FIT_KERNEL_NAME fitSplitVoxelBaseline
#include "builder/split_fit_kernel.h"

#include "builder/split_fit_kernels.h"

#include <algorithm>

namespace svr {

bool uniformFootprint(const SplitVoxel children[8], const FitParams& params, SplitVoxel& out) {
    std::uint16_t lo = 0xffff, hi = 0;
    std::uint32_t sum = 4; // rounds the mean to nearest
    for (int c = 0; c < 8; ++c) {
        if (!children[c].uniform()) return false;
        lo = std::min(lo, children[c].front);
        hi = std::max(hi, children[c].front);
        sum += children[c].front;
    }
    if (params.label ? lo != hi : !(float(hi - lo) < params.threshold)) return false;
    out = makeUniformVoxel(params.label ? lo : std::uint16_t(sum / 8));
    return true;
}

SplitVoxel fitSplitVoxel(const FitWindow& window, const FitParams& params) {
    SplitVoxel children[8], uniform;
    for (int c = 0; c < 8; ++c)
        children[c] = window.voxels[((2 + (c >> 2)) * kFitWindow + 2 + ((c >> 1) & 1)) * kFitWindow + 2 + (c & 1)];
    if (uniformFootprint(children, params, uniform)) return uniform;
    static const bool avx2 = fitAvx2Available();
    return avx2 ? fitSplitVoxelAvx2(window, params) : fitSplitVoxelBaseline(window, params);
}

SplitParts splitParts(const SplitVoxel& voxel) {
    SplitParts parts;
    if (voxel.uniform()) return parts;
    const CubeCut cut = cutUnitCube(decodePlaneNormal(voxel.plane), decodePlaneOffset(voxel.plane));
    parts.frontFraction = float(cut.frontVolume);
    parts.frontCentroid = cut.frontCentroid;
    parts.backCentroid = cut.backCentroid;
    return parts;
}

} // namespace svr
