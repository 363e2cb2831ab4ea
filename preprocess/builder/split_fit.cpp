// fitSplitVoxel and splitParts (split_fit.h). The fit itself is split_fit_kernel.h, compiled
// here for baseline x86-64 and in split_fit_avx2.cpp for AVX2; the choice is made once, from
// the CPU, and does not change results (the two builds return the same bits).
#define SVR_FIT_KERNEL_NAME fitSplitVoxelBaseline
#include "builder/split_fit_kernel.h"

#include "builder/split_fit_kernels.h"

#include <algorithm>

#include "core/hash.h"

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

namespace {

SplitParts cutParts(std::uint32_t plane) {
    const CubeCut cut = cutUnitCube(decodePlaneNormal(plane), decodePlaneOffset(plane));
    SplitParts parts;
    parts.frontFraction = float(cut.frontVolume);
    parts.frontCentroid = cut.frontCentroid;
    parts.backCentroid = cut.backCentroid;
    return parts;
}

// The parts depend on the plane word alone, and the builder asks for each split child in
// every one of the up to 27 windows it belongs to, close together in time: a direct-mapped
// cache per thread answers the repeats (measured: the exact cut was 15 % of a CT build).
struct PartsCache {
    static constexpr std::uint32_t kSlots = 1u << 14;
    std::uint64_t key[kSlots] = {}; // plane | 1 << 32 when filled
    SplitParts parts[kSlots];
};

} // namespace

SplitParts splitParts(const SplitVoxel& voxel) {
    if (voxel.uniform()) return SplitParts{};
    thread_local PartsCache cache;
    const std::uint32_t slot = mix32(voxel.plane) & (PartsCache::kSlots - 1);
    const std::uint64_t key = std::uint64_t(voxel.plane) | (std::uint64_t(1) << 32);
    if (cache.key[slot] != key) {
        cache.parts[slot] = cutParts(voxel.plane);
        cache.key[slot] = key;
    }
    return cache.parts[slot];
}

} // namespace svr
