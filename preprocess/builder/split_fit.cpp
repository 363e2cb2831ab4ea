// Starting point: every parent is uniform with the weighted mean of its 2x2x2 footprint.
// (The full fit of SPEC §4 replaces this.)
#include "builder/split_fit.h"

namespace svr {

SplitVoxel fitSplitVoxel(const FitWindow& window, const FitParams&) {
    float sum = 0.f;
    for (int k = 2; k < 4; ++k)
        for (int j = 2; j < 4; ++j)
            for (int i = 2; i < 4; ++i) {
                const SplitVoxel& v = window.voxels[(k * 6 + j) * 6 + i];
                sum += 0.5f * (float(v.front) + float(v.back));
            }
    return makeUniformVoxel(std::uint16_t(sum / 8.f + 0.5f));
}

SplitParts splitParts(const SplitVoxel&) { return SplitParts{}; }

} // namespace svr
