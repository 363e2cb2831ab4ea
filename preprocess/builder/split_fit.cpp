// fitSplitVoxel and splitParts (split_fit.h). The fit itself is split_fit_kernel.h, compiled
// here for baseline x86-64 and in split_fit_avx2.cpp for AVX2; the choice is made once, from
// the CPU, and does not change results (the two builds return the same bits).
#define SVR_FIT_KERNEL_NAME fitSplitVoxelBaseline
#include "builder/split_fit_kernel.h"

#include "builder/split_fit_kernels.h"

namespace svr {

SplitVoxel fitSplitVoxel(const FitWindow& window, const FitParams& params) {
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
