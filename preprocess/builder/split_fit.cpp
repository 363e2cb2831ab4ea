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
// cache per thread answers the repeats (measured: the exact cut was 15 % of a CT build, and
// 83 % of the calls were repeats). One 32-byte entry per slot, zero-initialised (a slot with
// frontFraction 0 is empty: every cached part has some F volume).
struct PartsSlot {
    std::uint32_t plane;
    float frontFraction;
    float front[3], back[3];
};
static_assert(sizeof(PartsSlot) == 32, "one slot per half cache line");
constexpr std::uint32_t kPartsSlots = 1u << 14;
thread_local PartsSlot tPartsCache[kPartsSlots];

} // namespace

SplitParts splitParts(const SplitVoxel& voxel) {
    if (voxel.uniform()) return SplitParts{};
    PartsSlot& slot = tPartsCache[mix32(voxel.plane) & (kPartsSlots - 1)];
    SplitParts parts;
    if (slot.plane == voxel.plane && slot.frontFraction != 0.f) {
        parts.frontFraction = slot.frontFraction;
        parts.frontCentroid = Vec3(slot.front[0], slot.front[1], slot.front[2]);
        parts.backCentroid = Vec3(slot.back[0], slot.back[1], slot.back[2]);
        return parts;
    }
    parts = cutParts(voxel.plane);
    slot = {voxel.plane, parts.frontFraction,
            {parts.frontCentroid.x, parts.frontCentroid.y, parts.frontCentroid.z},
            {parts.backCentroid.x, parts.backCentroid.y, parts.backCentroid.z}};
    return parts;
}

} // namespace svr
