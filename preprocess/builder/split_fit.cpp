// The split-voxel fit of SPEC §4. Coordinates are the parent's units with the parent centre at
// the origin: child (i, j, k) of the 6x6x6 window is centred at ((i - 2.5) / 2, ...), side 1/2.
// Sample weights are the product of per-axis weights 1/4, 1/2, 1, 1, 1/2, 1/4 (the product,
// not the minimum: it is the separable reading of "1 inside, 1/2 and 1/4 on the rings").
//
// Speed: the builder calls this for every voxel of every level >= 1, so the common cases leave
// early (a window whose whole value range is below the threshold cannot be separated by
// two-means either), nothing is allocated, the window grid's least-squares matrix is a
// constant (diagonal by symmetry) when every child is uniform, and every pass over the samples
// is branch-free with kLanes independent accumulators so that the compiler vectorises it
// (sample counts are padded to a multiple of kLanes with zero-weight samples).
#include "builder/split_fit.h"

#include <cmath>
#include <cstring>

#include "builder/split_fit_geometry.h"

namespace svr {
namespace {

constexpr int kLanes = 4;
constexpr int kMaxSamples = 2 * kFitWindowVoxels;
constexpr int kSweepBins = 128;
constexpr float kChildSide = 0.5f;
static_assert(kFitWindowVoxels % kLanes == 0, "the grid must fill whole lanes");

// Four floats as one value (GCC/Clang vector extensions, one SSE register on baseline x86-64):
// keeps the reductions vectorised without -ffast-math.
typedef float F4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));

inline F4 load4(const float* p) {
    F4 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store4(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
inline F4 splat(float s) { return F4{} + s; }
inline F4 when(I4 mask, F4 v) { return mask ? v : F4{}; }
inline float sum4(F4 v) { return (v[0] + v[1]) + (v[2] + v[3]); }

// The fixed window grid: positions, weights, footprint flags.
struct GridTables {
    alignas(32) float x[kFitWindowVoxels];
    alignas(32) float y[kFitWindowVoxels];
    alignas(32) float z[kFitWindowVoxels];
    alignas(32) float w[kFitWindowVoxels];
    alignas(32) float cell[kFitWindowVoxels];
    alignas(32) float foot[kFitWindowVoxels];
    float secondMoment = 0.f; // sum w x^2, the same on every axis; the cross terms vanish

    GridTables() {
        const float axisWeight[kFitWindow] = {0.25f, 0.5f, 1.f, 1.f, 0.5f, 0.25f};
        for (int k = 0; k < kFitWindow; ++k)
            for (int j = 0; j < kFitWindow; ++j)
                for (int i = 0; i < kFitWindow; ++i) {
                    const int index = (k * kFitWindow + j) * kFitWindow + i;
                    x[index] = (float(i) - 2.5f) * kChildSide;
                    y[index] = (float(j) - 2.5f) * kChildSide;
                    z[index] = (float(k) - 2.5f) * kChildSide;
                    w[index] = axisWeight[i] * axisWeight[j] * axisWeight[k];
                    cell[index] = 1.f;
                    foot[index] = (i == 2 || i == 3) && (j == 2 || j == 3) && (k == 2 || k == 3);
                    secondMoment += w[index] * x[index] * x[index];
                }
    }
};
const GridTables kGrid;
constexpr int kFootprint[8] = {86, 87, 92, 93, 122, 123, 128, 129}; // i, j, k in {2, 3}

// The weighted samples of one window. `cell` is 1 for a whole uniform child (its value may be a
// partial-volume mix of the two sides) and 0 for one part of a split child (a pure value).
struct Samples {
    int count = 0; // a multiple of kLanes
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

// Each child as a whole cube at its grid position with its mean value (a split child's F and B
// mixed by volume), the input of the partial-volume refinement: a split child tells where the
// plane crosses it through its fraction, which the centroids of its parts alone do not.
struct Cells {
    const float* v = nullptr;
    const float* w = nullptr;
    alignas(32) float ownV[kFitWindowVoxels];
    alignas(32) float ownW[kFitWindowVoxels];
    float frontFraction[kFitWindowVoxels]; // of each child; 1 when uniform
};

void gatherSamples(const FitWindow& window, Samples& s, Cells& cells) {
    bool allUniform = true;
    for (int i = 0; i < kFitWindowVoxels; ++i) allUniform &= window.voxels[i].uniform();
    if (allUniform) {
        s.grid = true;
        s.count = kFitWindowVoxels;
        s.x = kGrid.x;
        s.y = kGrid.y;
        s.z = kGrid.z;
        s.w = kGrid.w;
        s.cell = kGrid.cell;
        s.foot = kGrid.foot;
        for (int i = 0; i < kFitWindowVoxels; ++i) s.v[i] = float(window.voxels[i].front);
        for (int i = 0; i < kFitWindowVoxels; ++i) cells.frontFraction[i] = 1.f;
        cells.v = s.v;
        cells.w = kGrid.w;
        return;
    }
    s.grid = false;
    s.count = 0;
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const SplitVoxel& voxel = window.voxels[i];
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
        cells.ownV[i] = float(voxel.back) +
                        parts.frontFraction * (float(voxel.front) - float(voxel.back));
        if (front > 0.f)
            s.push(float(voxel.front), front, centre + parts.frontCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
        if (back > 0.f)
            s.push(float(voxel.back), back, centre + parts.backCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
    }
    while (s.count % kLanes) s.push(0.f, 0.f, Vec3(), 0.f, 0.f);
    s.x = s.ownX;
    s.y = s.ownY;
    s.z = s.ownZ;
    s.w = s.ownW;
    s.cell = s.ownCell;
    s.foot = s.ownFoot;
    cells.v = cells.ownV;
    cells.w = cells.ownW;
}

// True when all 216 voxels are the same uniform voxel: the commonest window (air, one label),
// checked on the 8-byte words so that it vectorises on any x86-64.
bool constantWindow(const FitWindow& window) {
    std::uint64_t first, diff = 0;
    std::memcpy(&first, &window.voxels[0], sizeof first);
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        std::uint64_t word;
        std::memcpy(&word, &window.voxels[i], sizeof word);
        diff |= word ^ first;
    }
    return diff == 0 && window.voxels[0].uniform();
}

// Value range of the whole window (both values of split voxels). Two voxels per step as eight
// 16-bit lanes, the plane lanes overwritten by the value lanes and the values offset by 0x8000
// so that SSE2's signed 16-bit min/max apply.
typedef short S8 __attribute__((vector_size(16)));
inline S8 splatShort(short v) { return S8{v, v, v, v, v, v, v, v}; }

void windowRange(const FitWindow& window, unsigned& lo, unsigned& hi) {
    const S8 valuesOnly = {0, 1, 0, 1, 4, 5, 4, 5};
    const S8 bias = splatShort(-32768);
    S8 mn = splatShort(32767), mx = splatShort(-32768);
    for (int i = 0; i < kFitWindowVoxels; i += 2) {
        S8 v;
        std::memcpy(&v, &window.voxels[i], sizeof v);
        v = __builtin_shuffle(v, valuesOnly) ^ bias;
        mn = mn < v ? mn : v;
        mx = mx > v ? mx : v;
    }
    int a = 32767, b = -32768;
    for (int l = 0; l < 8; ++l) {
        a = mn[l] < a ? mn[l] : a;
        b = mx[l] > b ? mx[l] : b;
    }
    lo = unsigned(a + 32768);
    hi = unsigned(b + 32768);
}

std::uint16_t roundStored(float v) {
    if (!(v > 0.f)) return 0;
    if (v >= 65535.f) return 65535;
    return std::uint16_t(v + 0.5f);
}

// Mean value of the 2x2x2 footprint (split children by their volume fractions).
float footprintMean(const FitWindow& window) {
    float sum = 0.f;
    for (int index : kFootprint) {
        const SplitVoxel& v = window.voxels[index];
        if (v.uniform()) {
            sum += float(v.front);
        } else {
            const float f = splitParts(v).frontFraction;
            sum += f * float(v.front) + (1.f - f) * float(v.back);
        }
    }
    return sum * 0.125f;
}

// Weighted 1-D two-means by Lloyd iteration from (min, max): its fixed point is the threshold
// of Otsu's criterion, t = (c_lo + c_hi) / 2. Returns false when one class is empty.
bool twoMeans(const Samples& s, float lo, float hi, float& cLo, float& cHi) {
    F4 tw{}, twv{};
    for (int i = 0; i < s.count; i += kLanes) {
        const F4 w = load4(s.w + i);
        tw += w;
        twv += w * load4(s.v + i);
    }
    const float totalW = sum4(tw), totalWV = sum4(twv);
    cLo = lo;
    cHi = hi;
    float t = 0.5f * (lo + hi);
    for (int iteration = 0; iteration < 12; ++iteration) {
        const F4 threshold = splat(t);
        F4 aw{}, awv{};
        for (int i = 0; i < s.count; i += kLanes) {
            const F4 v = load4(s.v + i);
            const F4 above = when(v > threshold, load4(s.w + i));
            aw += above;
            awv += above * v;
        }
        const float w = sum4(aw), wv = sum4(awv), wBelow = totalW - w;
        if (w <= 0.f || wBelow <= 1e-6f * totalW) return false;
        cHi = wv / w;
        cLo = (totalWV - wv) / wBelow;
        const float next = 0.5f * (cLo + cHi);
        if (std::fabs(next - t) < 0.01f) break;
        t = next;
    }
    return true;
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

// Least-squares gradient of value over position. On the grid the normal matrix is the constant
// diagonal kGrid.secondMoment (the positions are centred and symmetric), so g = sum w v p / m.
// Elsewhere the full weighted system, from raw moments of values taken relative to `reference`.
Vec3 gradient(const Samples& s, float reference) {
    if (s.grid) {
        F4 bx{}, by{}, bz{};
        for (int i = 0; i < kFitWindowVoxels; i += kLanes) {
            const F4 wv = load4(kGrid.w + i) * load4(s.v + i);
            bx += wv * load4(kGrid.x + i);
            by += wv * load4(kGrid.y + i);
            bz += wv * load4(kGrid.z + i);
        }
        return Vec3(sum4(bx), sum4(by), sum4(bz)) / kGrid.secondMoment;
    }
    // Moments: w, wx, wy, wz, wxx, wxy, wxz, wyy, wyz, wzz, wv, wvx, wvy, wvz.
    F4 m[14] = {};
    const F4 ref = splat(reference);
    for (int i = 0; i < s.count; i += kLanes) {
        const F4 w = load4(s.w + i), x = load4(s.x + i), y = load4(s.y + i), z = load4(s.z + i);
        const F4 wx = w * x, wy = w * y, wz = w * z, wv = w * (load4(s.v + i) - ref);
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
    for (int q = 0; q < 14; ++q) sum[q] = sum4(m[q]);
    const double w = sum[0], mx = sum[1] / w, my = sum[2] / w, mz = sum[3] / w;
    const double a[6] = {sum[4] - w * mx * mx, sum[5] - w * mx * my, sum[6] - w * mx * mz,
                         sum[7] - w * my * my, sum[8] - w * my * mz, sum[9] - w * mz * mz};
    const double b[3] = {sum[11] - sum[10] * mx, sum[12] - sum[10] * my, sum[13] - sum[10] * mz};
    double g[3];
    if (!solve3(a, b, g)) return Vec3();
    return Vec3(float(g[0]), float(g[1]), float(g[2]));
}

void project(const Samples& s, Vec3 n, float* proj) {
    const F4 nx = splat(n.x), ny = splat(n.y), nz = splat(n.z);
    for (int i = 0; i < s.count; i += kLanes)
        store4(proj + i, nx * load4(s.x + i) + ny * load4(s.y + i) + nz * load4(s.z + i));
}

// The plane position along n that maximises the summed gain of the samples in front of it
// (gain > 0: the sample prefers the F side). Samples are binned along n over [-range, range]
// (no sort; farther samples land in the end bins); the optimum is the middle of the first run
// of best bin boundaries, i.e. midway between the samples that bracket it, to within a bin.
float sweepOffset(const float* proj, const float* gain, int count, float range) {
    float bins[kSweepBins + 1];
    std::memset(bins, 0, sizeof(bins));
    const float scale = float(kSweepBins) / (2.f * range);
    for (int i = 0; i < count; ++i) {
        int b = int((proj[i] + range) * scale + 0.5f); // boundary index just above the sample
        b = b < 0 ? 0 : (b > kSweepBins ? kSweepBins : b);
        bins[b] += gain[i];
    }
    // bins[k] holds the samples between boundaries k - 1/2 and k + 1/2; boundary k + 1/2 has the
    // suffix sum from k + 1 in front of it. Boundaries are then at (k + 1/2) / scale - range.
    float front = 0.f, best = -INFINITY;
    int runStart = kSweepBins, runEnd = kSweepBins;
    for (int k = kSweepBins; k >= 0; --k) {
        if (front > best) {
            best = front;
            runStart = runEnd = k;
        } else if (front == best && runStart == k + 1) {
            runStart = k;
        }
        front += bins[k];
    }
    if (front > best) { // every sample in front: the plane lies below them all
        best = front;
        runStart = runEnd = -1;
    }
    return (0.5f * float(runStart + runEnd) + 0.5f) / scale - range;
}

// Means of the footprint samples wholly on each side of the plane (a child cube the plane
// crosses holds a mix); falls back to the whole window, then keeps the previous value.
void sideMeans(const Samples& s, const float* proj, float d, float cellHalf, float& front,
               float& back) {
    F4 fw{}, fwv{}, bw{}, bwv{}, wfw{}, wfwv{}, wbw{}, wbwv{};
    const F4 half = splat(cellHalf), plane = splat(d);
    for (int i = 0; i < s.count; i += kLanes) {
        const F4 margin = half * load4(s.cell + i), r = load4(proj + i) - plane;
        const F4 w = load4(s.w + i), v = load4(s.v + i), foot = load4(s.foot + i);
        const F4 wf = when(r > margin, w), wb = when(r < -margin, w);
        wfw += wf;
        wfwv += wf * v;
        wbw += wb;
        wbwv += wb * v;
        fw += wf * foot;
        fwv += wf * foot * v;
        bw += wb * foot;
        bwv += wb * foot * v;
    }
    const float footFront = sum4(fw), footBack = sum4(bw);
    const float winFront = sum4(wfw), winBack = sum4(wbw);
    if (footFront > 0.f) front = sum4(fwv) / footFront;
    else if (winFront > 0.f) front = sum4(wfwv) / winFront;
    if (footBack > 0.f) back = sum4(bwv) / footBack;
    else if (winBack > 0.f) back = sum4(wbwv) / winBack;
}

// Gauss-Newton on normal and offset with a partial-volume model: a child cube at signed
// distance r from the plane holds the F fraction clamp(1/2 + A r / side), A the cube's central
// section area for this normal (the true profile's slope at the plane). For a partial-volume
// window this is the model's least-squares plane. In a sharp window the cells inside the ramp
// hold pure values and push the plane away until it sits midway between the two classes, a
// soft maximum margin, which is the best guess such data allow.
void refinePlane(const Cells& cells, Vec3& n, float& d, float front, float back) {
    const float contrast = front - back;
    for (int iteration = 0; iteration < 3; ++iteration) {
        const float slope = centralSectionArea(n) / kChildSide;
        const float halfRamp = 0.5f / slope;
        const Vec3 helper = std::fabs(n.x) < 0.6f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 e1 = normalize(cross(n, helper)), e2 = cross(n, e1);
        // J = contrast slope (e1.p, e2.p, -1); the common factor is applied after the sums.
        F4 m[10] = {};
        const F4 nx = splat(n.x), ny = splat(n.y), nz = splat(n.z), plane = splat(d);
        const F4 ux = splat(e1.x), uy = splat(e1.y), uz = splat(e1.z);
        const F4 vx = splat(e2.x), vy = splat(e2.y), vz = splat(e2.z);
        const F4 ramp = splat(halfRamp), one = splat(1.f);
        const F4 offset = splat(back + 0.5f * contrast), gainR = splat(contrast * slope);
        for (int i = 0; i < kFitWindowVoxels; i += kLanes) {
            const F4 x = load4(kGrid.x + i), y = load4(kGrid.y + i), z = load4(kGrid.z + i);
            const F4 r = nx * x + ny * y + nz * z - plane;
            const I4 inside = (r > -ramp) & (r < ramp);
            const F4 w = when(inside, load4(cells.w + i));
            const F4 res = load4(cells.v + i) - (offset + gainR * r);
            const F4 u = ux * x + uy * y + uz * z, v = vx * x + vy * y + vz * z;
            const F4 wu = w * u, wv = w * v, wr = w * res;
            m[0] += wu * u;
            m[1] += wu * v;
            m[2] -= wu;
            m[3] += wv * v;
            m[4] -= wv;
            m[5] += w;
            m[6] += wr * u;
            m[7] += wr * v;
            m[8] -= wr;
            m[9] += when(inside & (w > F4{}), one);
        }
        if (sum4(m[9]) < 3.f) return;
        const double k = double(contrast) * slope;
        double a[6], b[3], x[3];
        for (int q = 0; q < 6; ++q) a[q] = sum4(m[q]) * k * k;
        for (int q = 0; q < 3; ++q) b[q] = sum4(m[6 + q]) * k;
        const double damping = 1e-3 * (a[0] + a[3] + a[5]);
        a[0] += damping;
        a[3] += damping;
        a[5] += damping;
        if (!solve3(a, b, x)) return;
        const float t0 = clampf(float(x[0]), -0.1f, 0.1f), t1 = clampf(float(x[1]), -0.1f, 0.1f);
        const float step = clampf(float(x[2]), -0.1f, 0.1f);
        n = normalize(n + e1 * t0 + e2 * t1);
        d += step;
        if (std::fabs(t0) + std::fabs(t1) < 1e-4f && std::fabs(step) < 1e-4f) return;
    }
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
    const float f = splitParts(voxel).frontFraction;
    if (f < 1e-3f) return makeUniformVoxel(back);
    if (f > 1.f - 1e-3f) return makeUniformVoxel(front);
    return voxel;
}

SplitVoxel fitScalar(const FitWindow& window, const FitParams& params) {
    if (constantWindow(window)) return window.voxels[0];
    unsigned lo, hi;
    windowRange(window, lo, hi);
    if (float(hi - lo) < params.threshold) return makeUniformVoxel(roundStored(footprintMean(window)));

    Samples s;
    Cells cells;
    gatherSamples(window, s, cells);
    float cLo, cHi;
    if (!twoMeans(s, float(lo), float(hi), cLo, cHi) || cHi - cLo < params.threshold)
        return makeUniformVoxel(roundStored(footprintMean(window)));

    const Vec3 g = gradient(s, 0.5f * (cLo + cHi));
    const float gl = length(g);
    // A real interface of contrast c has |g| ~ c / 3 over the window; symmetric data cancel.
    if (!(gl > 1e-3f * (cHi - cLo))) return makeUniformVoxel(roundStored(footprintMean(window)));
    Vec3 n = g / gl;

    alignas(32) float proj[kMaxSamples];
    alignas(32) float gain[kMaxSamples];
    project(s, n, proj);
    const float mid = 0.5f * (cLo + cHi);
    for (int i = 0; i < s.count; i += kLanes)
        store4(gain + i, load4(s.w + i) * (load4(s.v + i) - splat(mid)));
    float d = sweepOffset(proj, gain, s.count, std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    float front = cHi, back = cLo;
    float cellHalf = 0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    sideMeans(s, proj, d, cellHalf, front, back);
    refinePlane(cells, n, d, front, back);
    project(s, n, proj);
    cellHalf = 0.5f * kChildSide * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    sideMeans(s, proj, d, cellHalf, front, back);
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

SplitVoxel fitLabel(const FitWindow& window, const FitParams& params) {
    if (constantWindow(window)) return window.voxels[0];

    Samples s;
    Cells cells;
    gatherSamples(window, s, cells);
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
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const SplitVoxel& v = window.voxels[i];
        const float f = cells.frontFraction[i];
        const float inFront = (v.front == front ? f : 0.f) + (v.back == front ? 1.f - f : 0.f);
        const float inBack = (v.front == back ? f : 0.f) + (v.back == back ? 1.f - f : 0.f);
        const float both = inFront + inBack;
        cells.ownW[i] = kGrid.w[i] * both;
        cells.ownV[i] = both > 0.f ? inFront / both : 0.f;
    }
    cells.v = cells.ownV;
    cells.w = cells.ownW;
    refinePlane(cells, n, d, 1.f, 0.f);
    return finish(front, back, n, d);
}

} // namespace

SplitVoxel fitSplitVoxel(const FitWindow& window, const FitParams& params) {
    return params.label ? fitLabel(window, params) : fitScalar(window, params);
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
