// The split-voxel fit of SPEC §4. Coordinates are the parent's units with the parent centre at
// the origin: child (i, j, k) of the 6x6x6 window is centred at ((i - 2.5) / 2, ...), side 1/2.
// Sample weights are the product of per-axis weights 1/4, 1/2, 1, 1, 1/2, 1/4 (the product,
// not the minimum: it is the separable reading of "1 inside, 1/2 and 1/4 on the rings").
//
// Speed: the builder calls this for every voxel of every level >= 1, so the common cases leave
// early (a window whose whole value range is below the threshold cannot be separated by
// two-means either), nothing is allocated, and the window grid's least-squares matrix is a
// constant (diagonal by symmetry) when every child is uniform.
#include "builder/split_fit.h"

#include <cmath>
#include <cstring>

#include "builder/split_fit_geometry.h"

namespace svr {
namespace {

constexpr int kMaxSamples = 2 * kFitWindowVoxels;
constexpr int kSweepBins = 256;
constexpr float kChildSide = 0.5f;

// The fixed window grid: positions, weights, footprint flags.
struct GridTables {
    float x[kFitWindowVoxels], y[kFitWindowVoxels], z[kFitWindowVoxels], w[kFitWindowVoxels];
    float cell[kFitWindowVoxels];
    std::uint8_t foot[kFitWindowVoxels];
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
}
bool gRefine = true;
namespace {

// The weighted samples of one window. `cell` is 1 for a whole uniform child (its value may be a
// partial-volume mix of the two sides) and 0 for one part of a split child (a pure value).
struct Samples {
    int count = 0;
    bool grid = false; // every child uniform: positions and weights are kGrid's
    const float *x = nullptr, *y = nullptr, *z = nullptr, *w = nullptr, *cell = nullptr;
    const std::uint8_t* foot = nullptr;
    float v[kMaxSamples];
    float ownX[kMaxSamples], ownY[kMaxSamples], ownZ[kMaxSamples], ownW[kMaxSamples];
    float ownCell[kMaxSamples];
    std::uint8_t ownFoot[kMaxSamples];

    void push(float value, float weight, Vec3 p, float isCell, std::uint8_t inFoot) {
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
    float ownV[kFitWindowVoxels], ownW[kFitWindowVoxels];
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
            continue;
        }
        const SplitParts parts = splitParts(voxel);
        const float front = weight * parts.frontFraction, back = weight - front;
        cells.ownV[i] = float(voxel.back) +
                        parts.frontFraction * (float(voxel.front) - float(voxel.back));
        if (front > 0.f)
            s.push(float(voxel.front), front, centre + parts.frontCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
        if (back > 0.f)
            s.push(float(voxel.back), back, centre + parts.backCentroid * kChildSide, 0.f,
                   kGrid.foot[i]);
    }
    s.x = s.ownX;
    s.y = s.ownY;
    s.z = s.ownZ;
    s.w = s.ownW;
    s.cell = s.ownCell;
    s.foot = s.ownFoot;
    cells.v = cells.ownV;
    cells.w = cells.ownW;
}

// Value range of the whole window (both values of split voxels).
void windowRange(const FitWindow& window, int& lo, int& hi) {
    int a = 65535, b = 0;
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const int f = window.voxels[i].front, g = window.voxels[i].back;
        a = a < f ? a : f;
        a = a < g ? a : g;
        b = b > f ? b : f;
        b = b > g ? b : g;
    }
    lo = a;
    hi = b;
}

std::uint16_t roundStored(float v) {
    if (!(v > 0.f)) return 0;
    if (v >= 65535.f) return 65535;
    return std::uint16_t(v + 0.5f);
}

// Mean value of the 2x2x2 footprint (split children by their volume fractions).
float footprintMean(const FitWindow& window) {
    float sum = 0.f;
    for (int k = 2; k < 4; ++k)
        for (int j = 2; j < 4; ++j)
            for (int i = 2; i < 4; ++i) {
                const SplitVoxel& v = window.voxels[(k * kFitWindow + j) * kFitWindow + i];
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
    float totalW = 0.f, totalWV = 0.f;
    for (int i = 0; i < s.count; ++i) {
        totalW += s.w[i];
        totalWV += s.w[i] * s.v[i];
    }
    cLo = lo;
    cHi = hi;
    float t = 0.5f * (lo + hi);
    for (int iteration = 0; iteration < 16; ++iteration) {
        float w = 0.f, wv = 0.f;
        for (int i = 0; i < s.count; ++i) {
            const float above = s.v[i] > t ? s.w[i] : 0.f;
            w += above;
            wv += above * s.v[i];
        }
        const float wBelow = totalW - w;
        if (w <= 0.f || wBelow <= 0.f) return false;
        cHi = wv / w;
        cLo = (totalWV - wv) / wBelow;
        const float next = 0.5f * (cLo + cHi);
        if (std::fabs(next - t) < 1e-3f) break;
        t = next;
    }
    return true;
}

// Least-squares gradient of value over position. On the grid the normal matrix is the constant
// diagonal kGrid.secondMoment (the positions are centred and symmetric), so g = sum w v p / m.
Vec3 gradient(const Samples& s) {
    if (s.grid) {
        float bx = 0.f, by = 0.f, bz = 0.f;
        for (int i = 0; i < kFitWindowVoxels; ++i) {
            const float wv = kGrid.w[i] * s.v[i];
            bx += wv * kGrid.x[i];
            by += wv * kGrid.y[i];
            bz += wv * kGrid.z[i];
        }
        return Vec3(bx, by, bz) / kGrid.secondMoment;
    }
    double sw = 0, sx = 0, sy = 0, sz = 0, sv = 0;
    for (int i = 0; i < s.count; ++i) {
        sw += s.w[i];
        sx += s.w[i] * s.x[i];
        sy += s.w[i] * s.y[i];
        sz += s.w[i] * s.z[i];
        sv += s.w[i] * s.v[i];
    }
    const double mx = sx / sw, my = sy / sw, mz = sz / sw, mv = sv / sw;
    double a[6] = {0, 0, 0, 0, 0, 0}, b[3] = {0, 0, 0}; // xx xy xz yy yz zz
    for (int i = 0; i < s.count; ++i) {
        const double dx = s.x[i] - mx, dy = s.y[i] - my, dz = s.z[i] - mz;
        const double w = s.w[i], wv = w * (s.v[i] - mv);
        a[0] += w * dx * dx;
        a[1] += w * dx * dy;
        a[2] += w * dx * dz;
        a[3] += w * dy * dy;
        a[4] += w * dy * dz;
        a[5] += w * dz * dz;
        b[0] += wv * dx;
        b[1] += wv * dy;
        b[2] += wv * dz;
    }
    // Cramer's rule on the symmetric 3x3 system.
    const double c00 = a[3] * a[5] - a[4] * a[4], c01 = a[2] * a[4] - a[1] * a[5],
                 c02 = a[1] * a[4] - a[2] * a[3], c11 = a[0] * a[5] - a[2] * a[2],
                 c12 = a[1] * a[2] - a[0] * a[4], c22 = a[0] * a[3] - a[1] * a[1];
    const double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    if (!(std::fabs(det) > 1e-12 * sw * sw * sw)) return Vec3();
    return Vec3(float((c00 * b[0] + c01 * b[1] + c02 * b[2]) / det),
                float((c01 * b[0] + c11 * b[1] + c12 * b[2]) / det),
                float((c02 * b[0] + c12 * b[1] + c22 * b[2]) / det));
}

void project(const Samples& s, Vec3 n, float* proj) {
    for (int i = 0; i < s.count; ++i) proj[i] = n.x * s.x[i] + n.y * s.y[i] + n.z * s.z[i];
}

// The plane position along n that maximises the summed gain of the samples in front of it
// (gain > 0: the sample prefers the F side). Samples are binned along n (no sort); the optimum
// is the middle of the first run of best bin boundaries, i.e. midway between the samples that
// bracket it, to within a bin (3 sum|n| / 256 <= 0.02 voxel).
float sweepOffset(const float* proj, const float* gain, int count, float range) {
    float bins[kSweepBins];
    std::memset(bins, 0, sizeof(bins));
    const float scale = float(kSweepBins) / (2.f * range);
    for (int i = 0; i < count; ++i) {
        int b = int((proj[i] + range) * scale);
        b = b < 0 ? 0 : (b >= kSweepBins ? kSweepBins - 1 : b);
        bins[b] += gain[i];
    }
    // Boundary k lies below bin k; its front gain is the suffix sum from bin k.
    float front = 0.f, best = -INFINITY;
    int runStart = 0, runEnd = 0;
    for (int k = kSweepBins; k >= 0; --k) {
        if (k < kSweepBins) front += bins[k];
        if (front > best) {
            best = front;
            runStart = runEnd = k;
        } else if (front == best && runStart == k + 1) {
            runStart = k;
        }
    }
    return (0.5f * float(runStart + runEnd)) / scale - range;
}

// Means of the footprint samples wholly on each side of the plane (a child cube the plane
// crosses holds a mix); falls back to the whole window, then keeps the previous value.
void sideMeans(const Samples& s, const float* proj, float d, float cellHalf, float& front,
               float& back) {
    float fw[2] = {0.f, 0.f}, fwv[2] = {0.f, 0.f}, bw[2] = {0.f, 0.f}, bwv[2] = {0.f, 0.f};
    for (int i = 0; i < s.count; ++i) {
        const float margin = cellHalf * s.cell[i];
        const float r = proj[i] - d;
        const int foot = s.foot[i] ? 1 : 0;
        if (r > margin) {
            fw[foot] += s.w[i];
            fwv[foot] += s.w[i] * s.v[i];
        } else if (r < -margin) {
            bw[foot] += s.w[i];
            bwv[foot] += s.w[i] * s.v[i];
        }
    }
    if (fw[1] > 0.f) front = fwv[1] / fw[1];
    else if (fw[0] > 0.f) front = fwv[0] / fw[0];
    if (bw[1] > 0.f) back = bwv[1] / bw[1];
    else if (bw[0] > 0.f) back = bwv[0] / bw[0];
}

// Gauss-Newton on the offset with a partial-volume model: a child cube at signed distance r
// from the plane holds the F fraction clamp(1/2 + A r / side), A the cube's central section
// area for this normal (the true profile's slope at the plane). Cells on the ramp are the mixed
// ones; a sharp window has none there and keeps the sweep's midpoint.
float refineOffset(const Cells& cells, Vec3 n, float d, float front, float back) {
    const float contrast = front - back;
    const float slope = centralSectionArea(n) / kChildSide, halfRamp = 0.5f / slope;
    float proj[kFitWindowVoxels];
    for (int i = 0; i < kFitWindowVoxels; ++i)
        proj[i] = n.x * kGrid.x[i] + n.y * kGrid.y[i] + n.z * kGrid.z[i];
    for (int iteration = 0; iteration < 3; ++iteration) {
        float jtj = 0.f, jtr = 0.f;
        for (int i = 0; i < kFitWindowVoxels; ++i) {
            const float r = proj[i] - d;
            if (r <= -halfRamp || r >= halfRamp) continue;
            const float residual = cells.v[i] - (back + contrast * (0.5f + slope * r));
            jtj += cells.w[i];
            jtr += cells.w[i] * residual;
        }
        if (!(jtj > 0.f)) break;
        // d model / d d = -contrast slope for every cell on the ramp.
        const float step = clampf(-jtr / (jtj * contrast * slope), -0.25f, 0.25f);
        d += step;
        if (std::fabs(step) < 1e-4f) break;
    }
    return d;
}

// Solves the symmetric 3x3 system a x = b (a packed xx xy xz yy yz zz); false if singular.
bool solve3(const double a[6], const double b[3], double x[3]) {
    const double c00 = a[3] * a[5] - a[4] * a[4], c01 = a[2] * a[4] - a[1] * a[5],
                 c02 = a[1] * a[4] - a[2] * a[3], c11 = a[0] * a[5] - a[2] * a[2],
                 c12 = a[1] * a[2] - a[0] * a[4], c22 = a[0] * a[3] - a[1] * a[1];
    const double det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    const double scale = a[0] * a[3] * a[5];
    if (!(std::fabs(det) > 1e-9 * scale)) return false;
    x[0] = (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det;
    x[1] = (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det;
    x[2] = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
    return true;
}

// Gauss-Newton on normal and offset together with the same partial-volume ramp model. For a
// partial-volume window it is the model's least-squares plane; for a sharp window the samples
// inside the ramp push the plane away until it sits midway between the two classes, a soft
// maximum margin, which is the best guess the data allow.
void refinePlane(const Cells& cells, Vec3& n, float& d, float front, float back) {
    const float contrast = front - back;
    for (int iteration = 0; iteration < 3; ++iteration) {
        const float slope = centralSectionArea(n) / kChildSide;
        const float halfRamp = 0.5f / slope;
        // Tangent basis of the current normal.
        const Vec3 helper = std::fabs(n.x) < 0.6f ? Vec3(1, 0, 0) : Vec3(0, 1, 0);
        const Vec3 e1 = normalize(cross(n, helper)), e2 = cross(n, e1);
        double a[6] = {0, 0, 0, 0, 0, 0}, b[3] = {0, 0, 0};
        int used = 0;
        for (int i = 0; i < kFitWindowVoxels; ++i) {
            const Vec3 p(kGrid.x[i], kGrid.y[i], kGrid.z[i]);
            const float r = dot(n, p) - d;
            if (r <= -halfRamp || r >= halfRamp || cells.w[i] == 0.f) continue;
            const double res = cells.v[i] - (back + contrast * (0.5f + slope * r));
            const double k = double(contrast) * slope, w = cells.w[i];
            const double j0 = k * dot(e1, p), j1 = k * dot(e2, p), j2 = -k;
            a[0] += w * j0 * j0;
            a[1] += w * j0 * j1;
            a[2] += w * j0 * j2;
            a[3] += w * j1 * j1;
            a[4] += w * j1 * j2;
            a[5] += w * j2 * j2;
            b[0] += w * j0 * res;
            b[1] += w * j1 * res;
            b[2] += w * j2 * res;
            ++used;
        }
        if (used < 3) return;
        const double damping = 1e-3 * (a[0] + a[3] + a[5]);
        a[0] += damping;
        a[3] += damping;
        a[5] += damping;
        double x[3];
        if (!solve3(a, b, x)) return;
        const double t0 = std::fmax(-0.1, std::fmin(0.1, x[0]));
        const double t1 = std::fmax(-0.1, std::fmin(0.1, x[1]));
        n = normalize(n + e1 * float(t0) + e2 * float(t1));
        d += clampf(float(x[2]), -0.1f, 0.1f);
        if (std::fabs(t0) + std::fabs(t1) < 1e-4 && std::fabs(x[2]) < 1e-4) return;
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
    int lo, hi;
    windowRange(window, lo, hi);
    if (float(hi - lo) < params.threshold) return makeUniformVoxel(roundStored(footprintMean(window)));

    Samples s;
    Cells cells;
    gatherSamples(window, s, cells);
    float cLo, cHi;
    if (!twoMeans(s, float(lo), float(hi), cLo, cHi) || cHi - cLo < params.threshold)
        return makeUniformVoxel(roundStored(footprintMean(window)));

    const Vec3 g = gradient(s);
    const float gl = length(g);
    // A real interface of contrast c has |g| ~ c / 3 over the window; symmetric data cancel.
    if (!(gl > 1e-3f * (cHi - cLo))) return makeUniformVoxel(roundStored(footprintMean(window)));
    Vec3 n = g / gl;
    float l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
    float cubeHalf = 0.5f * l1, cellHalf = 0.5f * kChildSide * l1;

    float proj[kMaxSamples], gain[kMaxSamples];
    project(s, n, proj);
    float front = cHi, back = cLo, d = 0.f;
    for (int iteration = 0; iteration < 3; ++iteration) {
        const float mid = 0.5f * (front + back);
        for (int i = 0; i < s.count; ++i) gain[i] = s.w[i] * (s.v[i] - mid);
        d = sweepOffset(proj, gain, s.count, 3.f * cubeHalf);
        d = refineOffset(cells, n, d, front, back);
        sideMeans(s, proj, d, cellHalf, front, back);
    }
    if (gRefine) {
        refinePlane(cells, n, d, front, back);
        project(s, n, proj);
        l1 = std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z);
        cubeHalf = 0.5f * l1;
        cellHalf = 0.5f * kChildSide * l1;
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
        if (s.foot[i]) foot.add(std::uint16_t(s.v[i]), s.w[i]);
    return foot.label[foot.heaviest(-1)];
}

SplitVoxel fitLabel(const FitWindow& window, const FitParams& params) {
    const std::uint16_t first = window.voxels[0].front;
    bool single = true;
    for (int i = 0; i < kFitWindowVoxels; ++i)
        single &= (window.voxels[i].front == first) & (window.voxels[i].back == first);
    if (single) return makeUniformVoxel(first);

    Samples s;
    Cells cells;
    gatherSamples(window, s, cells);
    LabelWeights labels;
    float total = 0.f;
    for (int i = 0; i < s.count; ++i) {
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
    float gain[kMaxSamples];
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

    float proj[kMaxSamples];
    project(s, n, proj);
    float d = sweepOffset(proj, gain, s.count, 1.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z)));

    // The refinement sees each child's F membership (0 or 1, a split child's F fraction) and
    // ignores children of other labels.
    for (int i = 0; i < kFitWindowVoxels; ++i) {
        const SplitVoxel& v = window.voxels[i];
        float fFront = 1.f;
        if (!v.uniform()) fFront = splitParts(v).frontFraction;
        const float inFront = (v.front == front ? fFront : 0.f) + (v.back == front ? 1.f - fFront : 0.f);
        const float inBack = (v.front == back ? fFront : 0.f) + (v.back == back ? 1.f - fFront : 0.f);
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

