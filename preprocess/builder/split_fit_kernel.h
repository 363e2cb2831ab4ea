// The split-voxel fit of SPEC §4 (private: included once by split_fit.cpp for baseline x86-64
// and once by split_fit_avx2.cpp for AVX2, each naming it with SVR_FIT_KERNEL_NAME).
// Coordinates are the parent's units with the parent centre at the origin: child (i, j, k) of
// the 6x6x6 window is centred at ((i - 2.5) / 2, ...), side 1/2.
// Sample weights are the product of per-axis weights 1/4, 1/2, 1, 1, 1/2, 1/4 (the product,
// not the minimum: it is the separable reading of "1 inside, 1/2 and 1/4 on the rings").
//
// Speed: the builder calls this for every voxel of every level >= 1 whose window range reaches
// the threshold, about 2 M times per 100 MB of source at level 1, so
//  - nothing is allocated and every pass over the samples is branch-free over kLanes
//    independent accumulators (sample counts padded with zero-weight samples), so that it
//    vectorises without -ffast-math;
//  - the window's children are visited in 2x2x2 blocks, one block per vector: the refinement's
//    model only sees children within half a ramp of the plane, so whole blocks farther than that
//    are skipped (their lanes would add exact zeros: the sums are the same bits as a full pass);
//  - the all-uniform window (every window at level 1) has a constant sample geometry: positions,
//    weights and the least-squares matrix (diagonal by symmetry) are tables, and one pass gives
//    the two-means totals and the gradient together;
//  - the offset sweep bins into four interleaved histograms (shorter store-forwarding chains)
//    and finds its optimum from vectorised suffix sums and a vector maximum;
//  - the refinement's ramp slope (the cube's central section area) is a float closed form;
//  - the exact cube cut of the result (to drop planes that leave < 1/1000 of the cube) runs only
//    when a cheap lower bound of the smaller part does not already clear that fraction.
#pragma once

#include <cmath>
#include <cstring>

#include "builder/split_fit.h"
#include "builder/split_fit_geometry.h"
#include "builder/split_fit_grid.h"
#include "builder/split_fit_lanes.h"

namespace svr {
namespace {

using namespace fitlanes;
using namespace fitgrid;

constexpr int kMaxSamples = 2 * kFitWindowVoxels;
constexpr int kSweepBins = 128;
constexpr int kBinStride = kSweepBins + 8; // one histogram: bins 0..128, padded to whole vectors
static_assert(kFitBlockLanes == kLanes, "one block per vector");

const FitGrid& kGrid = kFitGrid;

// The weighted samples of one window. `cell` is 1 for a whole uniform child (its value may be a
// partial-volume mix of the two sides) and 0 for one part of a split child (a pure value).
struct Samples {
    int count = 0;     // a multiple of kLanes
    bool grid = false; // every child uniform: positions and weights are kGrid's
    const float *x = nullptr, *y = nullptr, *z = nullptr, *w = nullptr;
    const float *cell = nullptr, *foot = nullptr;
    alignas(32) float v[kMaxSamples];
    alignas(32) float ownX[kMaxSamples];
    alignas(32) float ownY[kMaxSamples];
    alignas(32) float ownZ[kMaxSamples];
    alignas(32) float ownW[kMaxSamples];
    alignas(32) float ownCell[kMaxSamples];
    alignas(32) float ownFoot[kMaxSamples];

    void push(float value, float weight, Vec3 p, float isCell, float inFoot) {
        v[count] = value;
        ownW[count] = weight;
        ownX[count] = p.x;
        ownY[count] = p.y;
        ownZ[count] = p.z;
        ownCell[count] = isCell;
        ownFoot[count] = inFoot;
        ++count;
    }
};

// Each child as a whole cube at its grid position (block order) with its mean value (a split
// child's F and B mixed by volume), the input of the partial-volume refinement: a split child
// tells where the plane crosses it through its fraction, which its parts' centroids do not.
struct Cells {
    const float* v = nullptr;
    const float* w = nullptr;
    alignas(32) float ownV[kFitWindowVoxels];
    alignas(32) float ownW[kFitWindowVoxels];
    float frontFraction[kFitWindowVoxels]; // of each child; 1 when uniform
};

// One pass over the window: whether every voxel is the same uniform voxel (the commonest
// window: air, one label), whether every voxel is uniform, and the value range (both values of
// split voxels). Two voxels per step as eight 16-bit lanes; the values are offset by 0x8000 so
// that SSE2's signed 16-bit min/max apply.
typedef short S8 __attribute__((vector_size(16)));
typedef long long L2 __attribute__((vector_size(16)));
inline S8 splatShort(short v) {
    return S8{v, v, v, v, v, v, v, v};
}

struct WindowScan {
    bool constant = false;
    bool allUniform = false;
    unsigned lo = 0, hi = 0;
};

WindowScan scanWindow(const FitWindow& window) {
    const S8 valuesOnly = {0, 1, 0, 1, 4, 5, 4, 5};
    const S8 swapValues = {1, 0, 2, 3, 5, 4, 6, 7};
    const S8 valueLanes = {-1, 0, 0, 0, -1, 0, 0, 0};
    const S8 bias = splatShort(-32768);
    S8 mn = splatShort(32767), mx = splatShort(-32768), mixed = S8{};
    L2 first, diff = L2{};
    {
        std::uint64_t word;
        std::memcpy(&word, &window.voxels[0], sizeof word);
        first = L2{(long long)word, (long long)word};
    }
    for (int i = 0; i < kFitWindowVoxels; i += 2) {
        S8 v;
        L2 words;
        std::memcpy(&v, &window.voxels[i], sizeof v);
        std::memcpy(&words, &window.voxels[i], sizeof words);
        diff |= words ^ first;
        mixed |= (v ^ __builtin_shuffle(v, swapValues)) & valueLanes;
        v = __builtin_shuffle(v, valuesOnly) ^ bias;
        mn = mn < v ? mn : v;
        mx = mx > v ? mx : v;
    }
    int a = 32767, b = -32768, m = 0;
    for (int l = 0; l < 8; ++l) {
        a = mn[l] < a ? mn[l] : a;
        b = mx[l] > b ? mx[l] : b;
        m |= mixed[l];
    }
    WindowScan scan;
    scan.allUniform = m == 0;
    scan.constant = (diff[0] | diff[1]) == 0 && window.voxels[0].uniform();
    scan.lo = unsigned(a + 32768);
    scan.hi = unsigned(b + 32768);
    return scan;
}

void gatherSamples(const FitWindow& window, bool allUniform, Samples& s, Cells& cells) {
    if (allUniform) {
        s.grid = true;
        s.count = kFitWindowVoxels;
        s.x = kGrid.x;
        s.y = kGrid.y;
        s.z = kGrid.z;
        s.w = kGrid.w;
        s.cell = kGrid.cell;
        s.foot = kGrid.foot;
        for (int i = 0; i < kFitWindowVoxels; ++i)
            s.v[i] = float(window.voxels[kGrid.voxel[i]].front);
        for (int i = 0; i < kFitWindowVoxels; ++i)
            cells.frontFraction[i] = 1.f;
        cells.v = s.v;
        cells.w = kGrid.w;
        return;
    }
    s.grid = false;
    s.count = 0;
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const SplitVoxel& voxel = window.voxels[kGrid.voxel[i]];
        const Vec3 centre(kGrid.x[i], kGrid.y[i], kGrid.z[i]);
        const float weight = kGrid.w[i];
        cells.ownW[i] = weight;
        if (voxel.uniform()) {
            s.push(float(voxel.front), weight, centre, 1.f, kGrid.foot[i]);
            cells.ownV[i] = float(voxel.front);
            cells.frontFraction[i] = 1.f;
            continue;
        }
        const SplitParts parts = splitParts(voxel);
        const float front = weight * parts.frontFraction, back = weight - front;
        cells.frontFraction[i] = parts.frontFraction;
        cells.ownV[i] =
            float(voxel.back) + parts.frontFraction * (float(voxel.front) - float(voxel.back));
        if (front > 0.f)
            s.push(float(voxel.front), front, centre + parts.frontCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
        if (back > 0.f)
            s.push(float(voxel.back), back, centre + parts.backCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
    }
    while (s.count % kLanes)
        s.push(0.f, 0.f, Vec3(), 0.f, 0.f);
    s.x = s.ownX;
    s.y = s.ownY;
    s.z = s.ownZ;
    s.w = s.ownW;
    s.cell = s.ownCell;
    s.foot = s.ownFoot;
    cells.v = cells.ownV;
    cells.w = cells.ownW;
}

std::uint16_t roundStored(float v) {
    if (!(v > 0.f)) return 0;
    if (v >= 65535.f) return 65535;
    return std::uint16_t(v + 0.5f);
}

// Mean value of the 2x2x2 footprint (split children by their volume fractions).
float footprintMean(const FitWindow& window) {
    float sum = 0.f;
    for (int lane = 0; lane < kLanes; ++lane) {
        const SplitVoxel& v = window.voxels[kGrid.voxel[kFootBlock * kLanes + lane]];
        if (v.uniform()) {
            sum += float(v.front);
        } else {
            const float f = splitParts(v).frontFraction;
            sum += f * float(v.front) + (1.f - f) * float(v.back);
        }
    }
    return sum * 0.125f;
}

// The same from gathered cells (block order), without cutting any cube again.
float footprintMean(const Cells& cells) {
    float sum = 0.f;
    for (int lane = 0; lane < kLanes; ++lane)
        sum += cells.v[kFootBlock * kLanes + lane];
    return sum * 0.125f;
}

// Weighted 1-D two-means by Lloyd iteration from (min, max): its fixed point is the threshold
// of Otsu's criterion, t = (c_lo + c_hi) / 2. Returns false when one class is empty.
bool twoMeans(const Samples& s, float totalW, float totalWV, float lo, float hi, float& cLo,
              float& cHi) {
    cLo = lo;
    cHi = hi;
    float t = 0.5f * (lo + hi);
    for (int iteration = 0; iteration < 12; ++iteration) {
        const VF threshold = splat(t);
        VF aw{}, awv{};
        for (int i = 0; i < s.count; i += kLanes) {
            const VF v = load8(s.v + i);
            const VF above = when(v > threshold, load8(s.w + i));
            aw += above;
            awv += above * v;
        }
        const float w = sum8(aw), wv = sum8(awv), wBelow = totalW - w;
        if (w <= 0.f || wBelow <= 1e-6f * totalW) return false;
        cHi = wv / w;
        cLo = (totalWV - wv) / wBelow;
        const float next = 0.5f * (cLo + cHi);
        if (std::fabs(next - t) < 0.01f) break;
        t = next;
    }
    return true;
}

void totals(const Samples& s, float& totalW, float& totalWV) {
    VF tw{}, twv{};
    for (int i = 0; i < s.count; i += kLanes) {
        const VF w = load8(s.w + i);
        tw += w;
        twv += w * load8(s.v + i);
    }
    totalW = sum8(tw);
    totalWV = sum8(twv);
}

// On the grid: the totals and the least-squares gradient in one pass. The normal matrix is the
// constant diagonal kGrid.secondMoment (the positions are centred and symmetric), so
// g = sum w v p / m.
Vec3 gridMoments(const Samples& s, float& totalWV) {
    VF a{}, bx{}, by{}, bz{};
    for (int i = 0; i < kFitWindowVoxels; i += kLanes) {
        const VF wv = load8(kGrid.w + i) * load8(s.v + i);
        a += wv;
        bx += wv * load8(kGrid.x + i);
        by += wv * load8(kGrid.y + i);
        bz += wv * load8(kGrid.z + i);
    }
    totalWV = sum8(a);
    return Vec3(sum8(bx), sum8(by), sum8(bz)) / kGrid.secondMoment;
}

// Solves the symmetric 3x3 system a x = b (a packed xx xy xz yy yz zz); false if singular.
bool solve3(const double a[6], const double b[3], double x[3]) {
    const double c00 = a[3] * a[5] - a[4] * a[4], c01 = a[2] * a[4] - a[1] * a[5],
                 c02 = a[1] * a[4] - a[2] * a[3], c11 = a[0] * a[5] - a[2] * a[2],
                 c12 = a[1] * a[2] - a[0] * a[4], c22 = a[0] * a[3] - a[1] * a[1];
    const double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    const double scale = std::fabs(a[0] * a[3] * a[5]);
    if (!(std::fabs(det) > 1e-9 * scale) || !(scale > 0.0)) return false;
    x[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det;
    x[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det;
    x[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
    return true;
}

// Least-squares gradient of value over position from the full weighted system (split children
// make the sample positions irregular), with raw moments of values taken relative to
// `reference`.
Vec3 gradient(const Samples& s, float reference) {
    // Moments: w, wx, wy, wz, wxx, wxy, wxz, wyy, wyz, wzz, wv, wvx, wvy, wvz.
    VF m[14] = {};
    const VF ref = splat(reference);
    for (int i = 0; i < s.count; i += kLanes) {
        const VF w = load8(s.w + i), x = load8(s.x + i), y = load8(s.y + i), z = load8(s.z + i);
        const VF wx = w * x, wy = w * y, wz = w * z, wv = w * (load8(s.v + i) - ref);
        m[0] += w;
        m[1] += wx;
        m[2] += wy;
        m[3] += wz;
        m[4] += wx * x;
        m[5] += wx * y;
        m[6] += wx * z;
        m[7] += wy * y;
        m[8] += wy * z;
        m[9] += wz * z;
        m[10] += wv;
        m[11] += wv * x;
        m[12] += wv * y;
        m[13] += wv * z;
    }
    double sum[14];
    for (int q = 0; q < 14; ++q)
        sum[q] = sum8(m[q]);
    const double w = sum[0], mx = sum[1] / w, my = sum[2] / w, mz = sum[3] / w;
    const double a[6] = {sum[4] - w * mx * mx, sum[5] - w * mx * my, sum[6] - w * mx * mz,
                         sum[7] - w * my * my, sum[8] - w * my * mz, sum[9] - w * mz * mz};
    const double b[3] = {sum[11] - sum[10] * mx, sum[12] - sum[10] * my, sum[13] - sum[10] * mz};
    double g[3];
    if (!solve3(a, b, g)) return Vec3();
    return Vec3(float(g[0]), float(g[1]), float(g[2]));
}

void project(const Samples& s, Vec3 n, float* proj) {
    const VF nx = splat(n.x), ny = splat(n.y), nz = splat(n.z);
    for (int i = 0; i < s.count; i += kLanes)
        store8(proj + i, nx * load8(s.x + i) + ny * load8(s.y + i) + nz * load8(s.z + i));
}

// The plane position along n that maximises the summed gain of the samples in front of it
// (gain > 0: the sample prefers the F side). Samples are binned along n over [-range, range]
// (no sort; farther samples land in the end bins); the optimum is the middle of the first run
// (from the top) of best bin boundaries, i.e. midway between the samples that bracket it, to
// within a bin. Four histograms, sample i in histogram i % 4, keep consecutive samples of one
// bin from waiting on each other's stores.
float sweepOffset(const float* proj, const float* gain, int count, float range) {
    alignas(32) int bin[kMaxSamples];
    const float scale = float(kSweepBins) / (2.f * range);
    const VF lift = splat(range * scale + 0.5f), vscale = splat(scale);
    const VF top = splat(float(kSweepBins) + 0.5f);
    for (int i = 0; i < count; i += kLanes) {
        VF t = load8(proj + i) * vscale + lift; // boundary index just above the sample
        t = select(t > VF{}, t, VF{});
        t = select(t < top, t, top);
        const VI b = toInt(t);
        std::memcpy(bin + i, &b, sizeof b);
    }
    alignas(32) float hist[4 * kBinStride];
    std::memset(hist, 0, sizeof(hist));
    for (int i = 0; i < count; ++i)
        hist[(i & 3) * kBinStride + bin[i]] += gain[i];
    // bins[k] holds the samples between boundaries k - 1/2 and k + 1/2; boundary k + 1/2 has
    // above[k] = the sum of bins k + 1 .. 128 in front of it. Boundaries are then at
    // (k + 1/2) / scale - range. Suffix sums per block of 8 bins, then the blocks' carries.
    constexpr int kBinBlocks = kBinStride / kLanes;
    alignas(32) float above[kBinStride];
    float blockSum[kBinBlocks];
    for (int b = 0; b < kBinBlocks; ++b) {
        const int o = b * kLanes;
        const VF bins = (load8(hist + o) + load8(hist + kBinStride + o)) +
                        (load8(hist + 2 * kBinStride + o) + load8(hist + 3 * kBinStride + o));
        // Exclusive suffix sums within the block: lane l gets the bins l + 1 .. 7.
        VF suffix = shiftDown1(bins);
        suffix += shiftDown1(suffix);
        suffix += shiftDown2(suffix);
        suffix += shiftDown4(suffix);
        store8(above + o, suffix);
        blockSum[b] = lane(suffix, 0) + lane(bins, 0);
    }
    float carry = 0.f;
    VF bestLanes = splat(-INFINITY);
    for (int b = kBinBlocks - 1; b >= 0; --b) {
        const VF total = load8(above + b * kLanes) + carry;
        store8(above + b * kLanes, total);
        bestLanes = select(total > bestLanes, total, bestLanes);
        carry += blockSum[b];
    }
    // The padding boundaries past 128 hold 0, as boundary 128 does: they change neither the
    // maximum nor, after the clamp, the top of its run.
    float best = lane(bestLanes, 0);
    for (int l = 1; l < kLanes; ++l)
        best = lane(bestLanes, l) > best ? lane(bestLanes, l) : best;
    int runEnd = kSweepBins, b = kBinBlocks - 1, bits;
    while (!(bits = movemask(load8(above + b * kLanes) == splat(best))))
        --b;
    runEnd = b * kLanes + 31 - __builtin_clz(unsigned(bits));
    runEnd = runEnd < kSweepBins ? runEnd : kSweepBins;
    int runStart = runEnd;
    while (runStart > 0 && above[runStart - 1] == best)
        --runStart;
    if (carry > best) runStart = runEnd = -1; // every sample in front: the plane lies below them
    return (0.5f * float(runStart + runEnd) + 0.5f) / scale - range;
}

// One side's mean from its weight and weighted sum in the footprint, else in the whole window;
// with neither, `mean` keeps its previous value.
inline void sideMean(float footW, float footWV, float windowW, float windowWV, float& mean) {
    if (footW > 0.f)
        mean = footWV / footW;
    else if (windowW > 0.f)
        mean = windowWV / windowW;
}

// Means of the footprint samples wholly on each side of the plane (a child cube the plane
// crosses holds a mix); falls back to the whole window, then keeps the previous value.
void sideMeans(const Samples& s, const float* proj, float d, float cellHalf, float& front,
               float& back) {
    VF fw{}, fwv{}, bw{}, bwv{}, wfw{}, wfwv{}, wbw{}, wbwv{};
    const VF half = splat(cellHalf), plane = splat(d);
    for (int i = 0; i < s.count; i += kLanes) {
        const VF margin = half * load8(s.cell + i), r = load8(proj + i) - plane;
        const VF w = load8(s.w + i), v = load8(s.v + i), foot = load8(s.foot + i);
        const VF wf = when(r > margin, w), wb = when(r < -margin, w);
        wfw += wf;
        wfwv += wf * v;
        wbw += wb;
        wbwv += wb * v;
        fw += wf * foot;
        fwv += wf * foot * v;
        bw += wb * foot;
        bwv += wb * foot * v;
    }
    sideMean(sum8(fw), sum8(fwv), sum8(wfw), sum8(wfwv), front);
    sideMean(sum8(bw), sum8(bwv), sum8(wbw), sum8(wbwv), back);
}

// The same on the grid, where every sample is a whole cell and the footprint is one block.
void gridSideMeans(const Samples& s, Vec3 n, float d, float& front, float& back) {
    const VF nx = splat(n.x), ny = splat(n.y), nz = splat(n.z), plane = splat(d);
    const VF margin = splat(0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)));
    VF fw{}, fwv{}, bw{}, bwv{}, footFw{}, footFwv{}, footBw{}, footBwv{};
    for (int i = 0; i < kFitWindowVoxels; i += kLanes) {
        const VF r =
            nx * load8(kGrid.x + i) + ny * load8(kGrid.y + i) + nz * load8(kGrid.z + i) - plane;
        const VF w = load8(kGrid.w + i), v = load8(s.v + i);
        const VF wf = when(r > margin, w), wb = when(r < -margin, w);
        fw += wf;
        fwv += wf * v;
        bw += wb;
        bwv += wb * v;
        if (i == kFootBlock * kLanes) {
            footFw = wf;
            footFwv = wf * v;
            footBw = wb;
            footBwv = wb * v;
        }
    }
    sideMean(sum8(footFw), sum8(footFwv), sum8(fw), sum8(fwv), front);
    sideMean(sum8(footBw), sum8(footBwv), sum8(bw), sum8(bwv), back);
}

// At most 0.1 (radian or child side) per step: the model is only locally linear.
inline float clampStep(float v) {
    return v < -0.1f ? -0.1f : (v > 0.1f ? 0.1f : v);
}

// Gauss-Newton on normal and offset with a partial-volume model: a child cube at signed
// distance r from the plane holds the F fraction clamp(1/2 + A r / side), A the cube's central
// section area for this normal (the true profile's slope at the plane). For a partial-volume
// window this is the model's least-squares plane. In a sharp window the cells inside the ramp
// hold pure values and push the plane away until it sits midway between the two classes, a
// soft maximum margin, which is the best guess such data allow. Only cells inside the ramp
// count, so only blocks whose centre lies within the ramp plus the block's reach are visited.
void refinePlane(const Cells& cells, Vec3& n, float& d, float front, float back) {
    const float contrast = front - back;
    for (int iteration = 0; iteration < 3; ++iteration) {
        const float slope = centralSectionArea(n) / kChildSide;
        const float halfRamp = 0.5f / slope;
        const Vec3 helper = std::fabs(n.x) < 0.6f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 e1 = normalize(cross(n, helper)), e2 = cross(n, e1);
        // A cell lies within a quarter of the child side per axis from its block's centre; the
        // slack covers the rounding of the cells' own r.
        const float reach =
            halfRamp + 0.25f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)) + 1e-4f;
        const VF nx = splat(n.x), ny = splat(n.y), nz = splat(n.z), plane = splat(d);
        int active[kBlockSlots], activeCount = 0;
        for (int b = 0; b < kBlockSlots; b += kLanes) {
            const VF r = nx * load8(kGrid.blockX + b) + ny * load8(kGrid.blockY + b) +
                         nz * load8(kGrid.blockZ + b) - plane;
            for (int bits = movemask(vabs8(r) < splat(reach)); bits; bits &= bits - 1)
                active[activeCount++] = b + __builtin_ctz(unsigned(bits));
        }
        // J = contrast slope (e1.p, e2.p, -1); the common factor is applied after the sums.
        VF m[10] = {};
        const VF ux = splat(e1.x), uy = splat(e1.y), uz = splat(e1.z);
        const VF vx = splat(e2.x), vy = splat(e2.y), vz = splat(e2.z);
        const VF ramp = splat(halfRamp), one = splat(1.f);
        const VF offset = splat(back + 0.5f * contrast), gainR = splat(contrast * slope);
        for (int q = 0; q < activeCount; ++q) {
            const int i = active[q] * kLanes;
            const VF x = load8(kGrid.x + i), y = load8(kGrid.y + i), z = load8(kGrid.z + i);
            const VF r = nx * x + ny * y + nz * z - plane;
            const VI inside = (r > -ramp) & (r < ramp);
            const VF w = when(inside, load8(cells.w + i));
            const VF res = load8(cells.v + i) - (offset + gainR * r);
            const VF u = ux * x + uy * y + uz * z, v = vx * x + vy * y + vz * z;
            const VF wu = w * u, wv = w * v, wr = w * res;
            m[0] += wu * u;
            m[1] += wu * v;
            m[2] -= wu;
            m[3] += wv * v;
            m[4] -= wv;
            m[5] += w;
            m[6] += wr * u;
            m[7] += wr * v;
            m[8] -= wr;
            m[9] += when(inside & (w > VF{}), one);
        }
        if (sum8(m[9]) < 3.f) return;
        const double k = double(contrast) * slope;
        double a[6], b[3], x[3];
        for (int q = 0; q < 6; ++q)
            a[q] = sum8(m[q]) * k * k;
        for (int q = 0; q < 3; ++q)
            b[q] = sum8(m[6 + q]) * k;
        const double damping = 1e-3 * (a[0] + a[3] + a[5]);
        a[0] += damping;
        a[3] += damping;
        a[5] += damping;
        if (!solve3(a, b, x)) return;
        const float t0 = clampStep(float(x[0])), t1 = clampStep(float(x[1]));
        const float step = clampStep(float(x[2]));
        n = normalize(n + e1 * t0 + e2 * t1);
        d += step;
        if (std::fabs(t0) + std::fabs(t1) < 1e-4f && std::fabs(step) < 1e-4f) return;
    }
}

// A lower bound of the volume of the unit cube on the smaller side of dot(n, p) = d (n unit):
// that part contains the box spanned from the nearest corner by t / (3 |n_k|) on each axis, t
// the plane's distance from that corner.
float smallerPartBound(Vec3 n, float d) {
    const Vec3 a = vabs(n);
    const float t = 0.5f * (a.x + a.y + a.z) - std::fabs(d);
    if (!(t > 0.f)) return 0.f;
    const float third = t / 3.f;
    auto side = [third](float c) { return third < c ? third / c : 1.f; };
    return side(a.x) * side(a.y) * side(a.z);
}

// The voxel for a plane that crosses the cube; a plane leaving less than a thousandth of the
// cube on one side (after quantisation) is no split: the voxel is uniform with the other side.
SplitVoxel finish(std::uint16_t front, std::uint16_t back, Vec3 n, float d) {
    const float cubeHalf = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    if (d >= cubeHalf) return makeUniformVoxel(back);
    if (d <= -cubeHalf) return makeUniformVoxel(front);
    const SplitVoxel voxel =
        makeSplitVoxel(front, back, n, clampf(d, -kSplitOffsetRange, kSplitOffsetRange));
    if (voxel.uniform()) return voxel;
    // The exact cut only where the bound (of the decoded plane, with a margin for its
    // rounding) does not show both parts above the limit.
    if (smallerPartBound(decodePlaneNormal(voxel.plane), decodePlaneOffset(voxel.plane)) > 2e-3f)
        return voxel;
    const float f = splitParts(voxel).frontFraction;
    if (f < 1e-3f) return makeUniformVoxel(back);
    if (f > 1.f - 1e-3f) return makeUniformVoxel(front);
    return voxel;
}

SplitVoxel fitScalar(const FitWindow& window, const FitParams& params) {
    const WindowScan scan = scanWindow(window);
    if (scan.constant) return window.voxels[0];
    if (float(scan.hi - scan.lo) < params.threshold)
        return makeUniformVoxel(roundStored(footprintMean(window)));

    Samples s;
    Cells cells;
    gatherSamples(window, scan.allUniform, s, cells);
    float totalW, totalWV;
    Vec3 g;
    if (s.grid) {
        totalW = kGrid.totalWeight;
        g = gridMoments(s, totalWV);
    } else {
        totals(s, totalW, totalWV);
    }
    float cLo, cHi;
    if (!twoMeans(s, totalW, totalWV, float(scan.lo), float(scan.hi), cLo, cHi) ||
        cHi - cLo < params.threshold)
        return makeUniformVoxel(roundStored(footprintMean(cells)));

    const float mid = 0.5f * (cLo + cHi);
    if (!s.grid) g = gradient(s, mid);
    const float gl = length(g);
    // A real interface of contrast c has |g| ~ c / 3 over the window; symmetric data cancel.
    if (!(gl > 1e-3f * (cHi - cLo))) return makeUniformVoxel(roundStored(footprintMean(cells)));
    Vec3 n = g / gl;

    alignas(32) float proj[kMaxSamples];
    alignas(32) float gain[kMaxSamples];
    project(s, n, proj);
    for (int i = 0; i < s.count; i += kLanes)
        store8(gain + i, load8(s.w + i) * (load8(s.v + i) - splat(mid)));
    float d = sweepOffset(proj, gain, s.count, std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    float front = cHi, back = cLo;
    if (s.grid) {
        gridSideMeans(s, n, d, front, back);
        refinePlane(cells, n, d, front, back);
        gridSideMeans(s, n, d, front, back);
    } else {
        float cellHalf = 0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
        sideMeans(s, proj, d, cellHalf, front, back);
        refinePlane(cells, n, d, front, back);
        project(s, n, proj);
        cellHalf = 0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
        sideMeans(s, proj, d, cellHalf, front, back);
    }
    return finish(roundStored(front), roundStored(back), n, d);
}

// ---- labels ----

struct LabelWeights {
    int count = 0;
    std::uint16_t label[kMaxSamples];
    float weight[kMaxSamples];

    void add(std::uint16_t l, float w) {
        for (int i = 0; i < count; ++i)
            if (label[i] == l) {
                weight[i] += w;
                return;
            }
        label[count] = l;
        weight[count] = w;
        ++count;
    }
    // Heaviest label; ties go to the smaller label so the result is deterministic.
    int heaviest(int skip) const {
        int best = -1;
        for (int i = 0; i < count; ++i) {
            if (i == skip) continue;
            if (best < 0 || weight[i] > weight[best] ||
                (weight[i] == weight[best] && label[i] < label[best]))
                best = i;
        }
        return best;
    }
};

std::uint16_t footprintMajority(const Samples& s) {
    LabelWeights foot;
    for (int i = 0; i < s.count; ++i)
        if (s.foot[i] > 0.f && s.w[i] > 0.f) foot.add(std::uint16_t(s.v[i]), s.w[i]);
    return foot.label[foot.heaviest(-1)];
}

// The offset along n whose F side holds `fraction` of the unit cube (the F volume decreases
// with d): bisection to 1e-4 voxel, below the codec's offset step (0.0017). A fraction of 0 or 1
// puts the plane outside the cube, so finish() makes the voxel uniform.
float volumeOffset(Vec3 n, float fraction) {
    const float h = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    if (!(fraction > 0.f)) return h;
    if (!(fraction < 1.f)) return -h;
    float lo = -h, hi = h;
    for (int iteration = 0; iteration < 14; ++iteration) {
        const float mid = 0.5f * (lo + hi);
        if (float(cutUnitCube(n, mid).frontVolume) > fraction)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5f * (lo + hi);
}

// Moves offset d into the range of offsets that misclassify the least weight of the
// footprint's whole uniform children of label F or B, at their centres, along n (the nearest
// such range when several tie); inside a range bounded by children it keeps a quarter of the
// gap from each, so that no centre lies on the plane. The parts of split children are left
// out: their centroids say less than their volume fractions, which the offset already keeps.
// A footprint without such children leaves d as it is.
float footprintClamp(const Samples& s, std::uint16_t front, std::uint16_t back, Vec3 n,
                     float d) {
    constexpr int kMaxFoot = kLanes; // the 8 children
    float proj[kMaxFoot], gain[kMaxFoot];
    int m = 0;
    for (int i = 0; i < s.count && m < kMaxFoot; ++i) {
        const std::uint16_t l = std::uint16_t(s.v[i]);
        if (!(s.foot[i] > 0.f) || !(s.w[i] > 0.f) || !(s.cell[i] > 0.f) ||
            (l != front && l != back))
            continue;
        float p = n.x * s.x[i] + n.y * s.y[i] + n.z * s.z[i], g = l == front ? s.w[i] : -s.w[i];
        int k = m++;
        for (; k > 0 && proj[k - 1] > p; --k) { // insertion sort by projection
            proj[k] = proj[k - 1];
            gain[k] = gain[k - 1];
        }
        proj[k] = p;
        gain[k] = g;
    }
    if (m == 0) return d;
    // Gap g lies below sample g: it misclassifies the F weight below it and the B weight above.
    float error[kMaxFoot + 1];
    float below = 0.f, above = 0.f;
    for (int k = 0; k < m; ++k)
        above += gain[k] < 0.f ? -gain[k] : 0.f;
    float best = INFINITY;
    for (int g = 0; g <= m; ++g) {
        error[g] = below + above;
        best = error[g] < best ? error[g] : best;
        if (g < m) {
            below += gain[g] > 0.f ? gain[g] : 0.f;
            above -= gain[g] < 0.f ? -gain[g] : 0.f;
        }
    }
    const float h = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    float out = d, distance = INFINITY;
    for (int g = 0; g <= m; ++g) {
        if (error[g] > best + 1e-6f * (1.f + best)) continue;
        const float lo = g == 0 ? -h : proj[g - 1], hi = g == m ? h : proj[g];
        if (!(hi > lo)) continue;
        const float margin = 0.25f * (hi - lo);
        const float a = g == 0 ? lo : lo + margin, b = g == m ? hi : hi - margin;
        const float c = d < a ? a : (d > b ? b : d);
        if (std::fabs(c - d) < distance) {
            distance = std::fabs(c - d);
            out = c;
        }
    }
    return out;
}

// The offset for a footprint whose F share (of its F and B volume) is `fraction`. It keeps that
// share of the cube on the F side, except on the grid (every child uniform: at level 1 the
// children are source voxels, sharp samples of the surface), where the share is only known to
// within the children the plane crosses, and the window's own offset `d`, which sees the sharp
// children on both sides of the surface, is kept within that margin: a quarter of a child's
// volume per child crossed. Measured on the atlas and the label phantom (docs/EVALUATION.md).
float footprintOffset(const Samples& s, const Cells& cells, Vec3 n, float d, float fraction) {
    if (!s.grid || !(fraction > 0.f) || !(fraction < 1.f)) return volumeOffset(n, fraction);
    const float half = 0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    int crossed = 0;
    for (int lane = 0; lane < kLanes; ++lane) {
        const int i = kFootBlock * kLanes + lane;
        if (!(cells.w[i] > 0.f)) continue; // a child of neither label
        const float r = n.x * kGrid.x[i] + n.y * kGrid.y[i] + n.z * kGrid.z[i] - d;
        crossed += std::fabs(r) < half;
    }
    const float margin = 0.25f * float(crossed) / 8.f;
    const float lo = volumeOffset(n, fraction + margin < 1.f ? fraction + margin : 1.f);
    const float hi = volumeOffset(n, fraction - margin > 0.f ? fraction - margin : 0.f);
    return d < lo ? lo : (d > hi ? hi : d);
}

SplitVoxel fitLabel(const FitWindow& window, const FitParams& params) {
    const WindowScan scan = scanWindow(window);
    if (scan.constant) return window.voxels[0];

    Samples s;
    Cells cells;
    gatherSamples(window, scan.allUniform, s, cells);
    LabelWeights labels;
    float total = 0.f;
    for (int i = 0; i < s.count; ++i) {
        if (!(s.w[i] > 0.f)) continue;
        labels.add(std::uint16_t(s.v[i]), s.w[i]);
        total += s.w[i];
    }
    const int fi = labels.heaviest(-1), bi = labels.heaviest(fi);
    if (bi < 0 || labels.weight[bi] < params.minorLabelFraction * total)
        return makeUniformVoxel(footprintMajority(s));
    const std::uint16_t front = labels.label[fi], back = labels.label[bi];

    // Fisher direction: from the B centroid to the F centroid.
    Vec3 cf, cb;
    float wf = 0.f, wb = 0.f;
    alignas(32) float gain[kMaxSamples];
    for (int i = 0; i < s.count; ++i) {
        const std::uint16_t l = std::uint16_t(s.v[i]);
        const Vec3 p(s.x[i], s.y[i], s.z[i]);
        gain[i] = 0.f;
        if (l == front) {
            cf += p * s.w[i];
            wf += s.w[i];
            gain[i] = s.w[i];
        } else if (l == back) {
            cb += p * s.w[i];
            wb += s.w[i];
            gain[i] = -s.w[i];
        }
    }
    const Vec3 axis = cf / wf - cb / wb;
    const float al = length(axis);
    if (!(al > 1e-4f)) return makeUniformVoxel(footprintMajority(s));
    Vec3 n = axis / al;

    alignas(32) float proj[kMaxSamples];
    project(s, n, proj);
    float d = sweepOffset(proj, gain, s.count, std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));

    // The refinement sees each child's F membership (0 or 1, a split child's F fraction) and
    // ignores children of other labels.
    float footFront = 0.f, footBack = 0.f;
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const SplitVoxel& v = window.voxels[kGrid.voxel[i]];
        const float f = cells.frontFraction[i];
        const float inFront = (v.front == front ? f : 0.f) + (v.back == front ? 1.f - f : 0.f);
        const float inBack = (v.front == back ? f : 0.f) + (v.back == back ? 1.f - f : 0.f);
        const float both = inFront + inBack;
        cells.ownW[i] = kGrid.w[i] * both;
        cells.ownV[i] = both > 0.f ? inFront / both : 0.f;
        footFront += kGrid.foot[i] * inFront;
        footBack += kGrid.foot[i] * inBack;
    }
    cells.v = cells.ownV;
    cells.w = cells.ownW;
    refinePlane(cells, n, d, 1.f, 0.f);
    // The window gives the normal, not the offset: its apron holds 19 of its 27 units of weight,
    // so the window's best plane follows the surface beyond the voxel: inside a convex outline
    // (gyri, the brain's rim), outside a concave one. Silhouettes are convex outlines: split's
    // shrank, more at every level (docs/EVALUATION.md, "The atlas silhouette"). So the offset
    // keeps the voxel's own F volume (the F share of its children's F and B), and then
    // classifies its uniform children best.
    if (footFront + footBack > 0.f)
        d = footprintOffset(s, cells, n, d, footFront / (footFront + footBack));
    d = footprintClamp(s, front, back, n, d);
    return finish(front, back, n, d);
}

} // namespace

SplitVoxel SVR_FIT_KERNEL_NAME(const FitWindow& window, const FitParams& params) {
    const SplitVoxel voxel = params.label ? fitLabel(window, params) : fitScalar(window, params);
#if defined(SVR_FIT_AVX2)
    // Measured: without this, SSE code run after the fit (splitParts, the builder) is twice as
    // slow on this project's AMD machines, as if some exit left the upper halves dirty.
    _mm256_zeroupper();
#endif
    return voxel;
}

} // namespace svr
