// The cube-plane formulas: with a = |n| (all components >= 0 after mirroring the axes) and
// q = mirrored p + 1/2 in [0, 1]^3, the region { a.q <= t } of the unit cube has, by
// inclusion-exclusion over the 8 vertices v (signs s_v = (-1)^|v|, Pi = a0 a1 a2),
//   volume        V   = 1 / (6 Pi)      sum s_v (t - a.v)+^3
//   moment        M_k = 1 / (24 Pi a_k) sum s_v (t - a.v)+^4 + 1 / (6 Pi) sum s_v v_k (t - a.v)+^3
//   section area  A   = 1 / (2 Pi)      sum s_v (t - a.v)+^2      (= dV / dt)
// (M_k follows from dV/da_k = -dM_k/dt). The sums cancel strongly when a component is small,
// so they run in double, always on the smaller side of the cut, with components clamped to
// kMinComponent; the clamp tilts the plane by at most 5e-5 rad, far below the codec's 0.15 deg.
#include "builder/split_fit_geometry.h"

#include <cmath>

namespace svr {
namespace {

constexpr double kMinComponent = 5e-5;

inline double maxd(double a, double b) {
    return a > b ? a : b;
}
inline double mind(double a, double b) {
    return a < b ? a : b;
}

struct Mirrored {
    double a[3];
    double sign[3];
    double sum;
    double product;
};

// n must be unit length (callers normalise).
Mirrored mirror(Vec3 n) {
    Mirrored m{};
    m.sum = 0.0;
    m.product = 1.0;
    for (int k = 0; k < 3; ++k) {
        const double c = double(n[k]);
        m.sign[k] = c >= 0.0 ? 1.0 : -1.0;
        m.a[k] = maxd(c >= 0.0 ? c : -c, kMinComponent);
        m.sum += m.a[k];
        m.product *= m.a[k];
    }
    return m;
}

inline double cube(double x) {
    return x * x * x;
}

// Volume and moments (in q) of { a.q <= t } for 0 <= t <= sum / 2. Branch-free over the
// corners; 1 / (24 Pi a_k) is written as a_i a_j / (24 Pi^2) to need one division.
void lowerRegion(const Mirrored& m, double t, double& volume, double moment[3]) {
    double v3 = 0.0, v4 = 0.0, vk[3] = {0.0, 0.0, 0.0};
    for (int corner = 0; corner < 8; ++corner) {
        const int b0 = corner & 1, b1 = (corner >> 1) & 1, b2 = (corner >> 2) & 1;
        const double r = maxd(t - (b0 * m.a[0] + b1 * m.a[1] + b2 * m.a[2]), 0.0);
        const double r3 = (((b0 + b1 + b2) & 1) ? -1.0 : 1.0) * cube(r);
        v3 += r3;
        v4 += r3 * r;
        vk[0] += b0 ? r3 : 0.0;
        vk[1] += b1 ? r3 : 0.0;
        vk[2] += b2 ? r3 : 0.0;
    }
    const double inv = 1.0 / (6.0 * m.product);
    volume = v3 * inv;
    const double quarter = 0.25 * v4 * inv / m.product;
    moment[0] = quarter * m.a[1] * m.a[2] + vk[0] * inv;
    moment[1] = quarter * m.a[0] * m.a[2] + vk[1] * inv;
    moment[2] = quarter * m.a[0] * m.a[1] + vk[2] * inv;
}

} // namespace

CubeCut cutUnitCube(Vec3 n, float d) {
    CubeCut cut;
    const float len2 = dot(n, n);
    if (!(len2 > 0.f)) return cut;
    if (std::fabs(len2 - 1.f) > 1e-6f) { // scale the plane to a unit normal
        const float len = std::sqrt(len2);
        n = n / len;
        d /= len;
    }
    const Mirrored m = mirror(n);
    const double t = double(d) + 0.5 * m.sum; // front side: a.q > t
    if (t <= 0.0) return cut;
    if (t >= m.sum) {
        cut.frontVolume = 0.0;
        return cut;
    }
    double small = 0.0, moment[3];
    double frontMoment[3], backMoment[3];
    if (t <= 0.5 * m.sum) {
        lowerRegion(m, t, small, moment); // the back side, directly
        cut.frontVolume = 1.0 - small;
        for (int k = 0; k < 3; ++k) {
            backMoment[k] = moment[k];
            frontMoment[k] = 0.5 - moment[k];
        }
    } else {
        lowerRegion(m, m.sum - t, small, moment); // the front side, in q' = 1 - q
        cut.frontVolume = small;
        for (int k = 0; k < 3; ++k) {
            frontMoment[k] = small - moment[k];
            backMoment[k] = 0.5 - frontMoment[k];
        }
    }
    // Centroids in p; a vanishing part keeps a finite centroid clamped into the cube.
    const double frontVolume = cut.frontVolume, backVolume = 1.0 - frontVolume;
    const double invFront = frontVolume > 1e-12 ? 1.0 / frontVolume : 0.0;
    const double invBack = backVolume > 1e-12 ? 1.0 / backVolume : 0.0;
    for (int k = 0; k < 3; ++k) {
        const double cf = frontVolume > 1e-12 ? frontMoment[k] * invFront : 0.5;
        const double cb = backVolume > 1e-12 ? backMoment[k] * invBack : 0.5;
        cut.frontCentroid[k] = float(m.sign[k] * (mind(maxd(cf, 0.0), 1.0) - 0.5));
        cut.backCentroid[k] = float(m.sign[k] * (mind(maxd(cb, 0.0), 1.0) - 0.5));
    }
    return cut;
}

// Closed form in float (the fit calls this in every refinement step): with the components
// sorted a0 <= a1 <= a2, the central section is a parallelogram of area 1 / a2 when
// a0 + a1 <= a2, else the hexagon of the inclusion-exclusion sum above, which simplifies to
// (a0 (a1 + a2) - (a0^2 + (a2 - a1)^2) / 2) / (2 a0 a1 a2). There a0 > a2 - a1 >= 0, and the
// subtracted part is below a0^2, so nothing cancels and no clamping is needed.
float centralSectionArea(Vec3 n) {
    if (!(dot(n, n) > 0.f)) return 1.f;
    const Vec3 a = vabs(normalize(n));
    const float lo0 = a.x < a.y ? a.x : a.y, hi0 = a.x < a.y ? a.y : a.x;
    const float lo = lo0 < a.z ? lo0 : a.z, hi = hi0 > a.z ? hi0 : a.z;
    const float mid = a.x + a.y + a.z - lo - hi;
    if (lo + mid <= hi) return 1.f / hi;
    const float gap = hi - mid;
    return (lo * (mid + hi) - 0.5f * (lo * lo + gap * gap)) / (2.f * lo * mid * hi);
}

} // namespace svr
