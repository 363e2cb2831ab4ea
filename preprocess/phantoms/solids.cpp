#include "phantoms/solids.h"

#include <algorithm>
#include <cmath>

namespace svr::phantoms {

namespace {

constexpr double kHuge = 1e300;
constexpr double kTiny = 1e-14;

D3 cross(D3 a, D3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
D3 normalized(D3 a) {
    double l = std::sqrt(dot(a, a));
    return l > 0 ? a * (1.0 / l) : D3{0, 0, 1};
}

Spans everything() {
    Spans s;
    s.count = 1;
    s.lo[0] = -kHuge;
    s.hi[0] = kHuge;
    return s;
}

void push(Spans& s, double lo, double hi) {
    if (hi <= lo || s.count == Spans::kMax) return;
    s.lo[s.count] = lo;
    s.hi[s.count] = hi;
    ++s.count;
}

// {x : lo <= a + b x < hi}.
Spans linearSpan(double a, double b, double lo, double hi) {
    Spans s;
    if (std::fabs(b) < kTiny) {
        if (a >= lo && a < hi) s = everything();
        return s;
    }
    double x0 = (lo - a) / b, x1 = (hi - a) / b;
    push(s, std::min(x0, x1), std::max(x0, x1));
    return s;
}

void applyLinear(Spans& s, double a, double b, double lo, double hi) {
    s = intersect(s, linearSpan(a, b, lo, hi));
}

// Local bounding half extents of the shape (before rotation).
D3 localHalfExtents(const Solid& s) {
    switch (s.shape) {
    case Shape::Ellipsoid:
    case Shape::Box:
        return s.size;
    case Shape::Cylinder:
    case Shape::Cone:
        return {s.size.x, s.size.x, s.size.z};
    case Shape::Torus:
        return {s.size.x + s.size.y, s.size.x + s.size.y, s.size.y};
    }
    return s.size;
}

Solid finish(Solid s) {
    D3 half = localHalfExtents(s);
    double hw[3];
    for (int j = 0; j < 3; ++j) {
        double sum = 0, sumSq = 0;
        for (int i = 0; i < 3; ++i) {
            double r = s.rot[i][j] * half[i];
            sum += std::fabs(r);
            sumSq += r * r;
        }
        // An ellipsoid's extent along an axis is exact; other shapes use their local box.
        hw[j] = (s.shape == Shape::Ellipsoid ? std::sqrt(sumSq) : sum) + 1.0;
    }
    s.boxLo = {s.centre.x - hw[0], s.centre.y - hw[1], s.centre.z - hw[2]};
    s.boxHi = {s.centre.x + hw[0], s.centre.y + hw[1], s.centre.z + hw[2]};
    return s;
}

D3 toLocal(const Solid& s, D3 p) {
    D3 d = p - s.centre;
    return {dot(s.rot[0], d), dot(s.rot[1], d), dot(s.rot[2], d)};
}

// Spans of a row where the squared distance from the local z axis is below r2.
Spans radialSpans(D3 a, D3 b, double r2) {
    return quadraticBelowZero(b.x * b.x + b.y * b.y, 2 * (a.x * b.x + a.y * b.y),
                              a.x * a.x + a.y * a.y - r2);
}

Spans rowSpans(const Solid& s, D3 a, D3 b) {
    switch (s.shape) {
    case Shape::Ellipsoid: {
        D3 ie = {1 / (s.size.x * s.size.x), 1 / (s.size.y * s.size.y), 1 / (s.size.z * s.size.z)};
        double qa = dot(b * b, ie), qb = 2 * dot(a * b, ie), qc = dot(a * a, ie);
        Spans out = quadraticBelowZero(qa, qb, qc - 1);
        if (s.inner > 0) out = subtract(out, quadraticBelowZero(qa, qb, qc - s.inner * s.inner));
        return out;
    }
    case Shape::Box: {
        Spans out = everything();
        for (int i = 0; i < 3 && out.count; ++i)
            applyLinear(out, a[i], b[i], -s.size[i], s.size[i]);
        return out;
    }
    case Shape::Cylinder: {
        Spans out = linearSpan(a.z, b.z, -s.size.z, s.size.z);
        if (!out.count) return out;
        out = intersect(out, radialSpans(a, b, s.size.x * s.size.x));
        if (s.inner > 0) out = subtract(out, radialSpans(a, b, s.inner * s.inner));
        return out;
    }
    case Shape::Cone: {
        double h = s.size.z, k = s.size.x / (2 * h), k2 = k * k;
        Spans out = linearSpan(a.z, b.z, -h, h);
        if (!out.count) return out;
        // rho^2 < k^2 (h - z)^2 with h - z = u + v x.
        double u = h - a.z, v = -b.z;
        Spans q = quadraticBelowZero(b.x * b.x + b.y * b.y - k2 * v * v,
                                     2 * (a.x * b.x + a.y * b.y) - 2 * k2 * u * v,
                                     a.x * a.x + a.y * a.y - k2 * u * u);
        return intersect(out, q);
    }
    case Shape::Torus: {
        double major = s.size.x, minor = s.size.y;
        if (std::fabs(b.z) < kTiny) {
            // The row is perpendicular to the axis: the distance from the ring's plane is fixed,
            // so the cross-section is an annulus of radii major -+ w.
            double w2 = minor * minor - a.z * a.z;
            Spans out;
            if (w2 <= 0) return out;
            double w = std::sqrt(w2);
            out = radialSpans(a, b, (major + w) * (major + w));
            if (major - w > 0) out = subtract(out, radialSpans(a, b, (major - w) * (major - w)));
            return out;
        }
        // Oblique row: the caller tests voxels inside these bounding spans one by one.
        Spans out = linearSpan(a.z, b.z, -minor, minor);
        return intersect(out, radialSpans(a, b, (major + minor) * (major + minor)));
    }
    }
    return Spans{};
}

} // namespace

Rot identityRot() {
    return {{D3{1, 0, 0}, D3{0, 1, 0}, D3{0, 0, 1}}};
}

Rot eulerRot(double degX, double degY, double degZ) {
    const double k = M_PI / 180.0;
    double cx = std::cos(degX * k), sx = std::sin(degX * k);
    double cy = std::cos(degY * k), sy = std::sin(degY * k);
    double cz = std::cos(degZ * k), sz = std::sin(degZ * k);
    // Local-to-volume M = Rz * Ry * Rx; the rows of rot are the columns of M.
    double m[3][3] = {{cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx},
                      {sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx},
                      {-sy, cy * sx, cy * cx}};
    Rot r;
    for (int i = 0; i < 3; ++i)
        r[i] = {m[0][i], m[1][i], m[2][i]};
    return r;
}

Rot axisRot(D3 axis) {
    D3 n = normalized(axis);
    D3 helper = std::fabs(n.x) < 0.9 ? D3{1, 0, 0} : D3{0, 1, 0};
    D3 u = normalized(cross(helper, n));
    D3 v = cross(n, u);
    return {{u, v, n}};
}

Solid makeEllipsoid(D3 centre, D3 semi, const Rot& rot, std::uint16_t value, double hollow) {
    Solid s;
    s.shape = Shape::Ellipsoid;
    s.centre = centre;
    s.rot = rot;
    s.size = semi;
    s.inner = hollow;
    s.value = value;
    return finish(s);
}

Solid makeSphere(D3 centre, double radius, std::uint16_t value) {
    return makeEllipsoid(centre, {radius, radius, radius}, identityRot(), value);
}

Solid makeBox(D3 centre, D3 half, const Rot& rot, std::uint16_t value) {
    Solid s;
    s.shape = Shape::Box;
    s.centre = centre;
    s.rot = rot;
    s.size = half;
    s.value = value;
    return finish(s);
}

Solid makeCylinder(D3 centre, double radius, double halfHeight, const Rot& rot, std::uint16_t value,
                   double innerRadius) {
    Solid s;
    s.shape = Shape::Cylinder;
    s.centre = centre;
    s.rot = rot;
    s.size = {radius, radius, halfHeight};
    s.inner = innerRadius;
    s.value = value;
    return finish(s);
}

Solid makeCone(D3 centre, double baseRadius, double halfHeight, const Rot& rot,
               std::uint16_t value) {
    Solid s;
    s.shape = Shape::Cone;
    s.centre = centre;
    s.rot = rot;
    s.size = {baseRadius, baseRadius, halfHeight};
    s.value = value;
    return finish(s);
}

Solid makeTorus(D3 centre, double major, double minor, const Rot& rot, std::uint16_t value) {
    Solid s;
    s.shape = Shape::Torus;
    s.centre = centre;
    s.rot = rot;
    s.size = {major, minor, 0};
    s.value = value;
    return finish(s);
}

bool contains(const Solid& s, D3 p) {
    D3 l = toLocal(s, p);
    switch (s.shape) {
    case Shape::Ellipsoid: {
        double q = l.x * l.x / (s.size.x * s.size.x) + l.y * l.y / (s.size.y * s.size.y) +
                   l.z * l.z / (s.size.z * s.size.z);
        return q < 1 && q >= s.inner * s.inner;
    }
    case Shape::Box:
        for (int i = 0; i < 3; ++i)
            if (!(l[i] >= -s.size[i] && l[i] < s.size[i])) return false;
        return true;
    case Shape::Cylinder: {
        double r2 = l.x * l.x + l.y * l.y;
        return l.z >= -s.size.z && l.z < s.size.z && r2 < s.size.x * s.size.x &&
               r2 >= s.inner * s.inner;
    }
    case Shape::Cone: {
        double h = s.size.z, k = s.size.x / (2 * h), r2 = l.x * l.x + l.y * l.y;
        return l.z >= -h && l.z < h && r2 < k * k * (h - l.z) * (h - l.z);
    }
    case Shape::Torus: {
        double rho = std::sqrt(l.x * l.x + l.y * l.y) - s.size.x;
        return rho * rho + l.z * l.z < s.size.y * s.size.y;
    }
    }
    return false;
}

Spans quadraticBelowZero(double a, double b, double c) {
    Spans s;
    if (std::fabs(a) < kTiny) {
        if (std::fabs(b) < kTiny) {
            if (c < 0) s = everything();
        } else if (b > 0) {
            push(s, -kHuge, -c / b);
        } else {
            push(s, -c / b, kHuge);
        }
        return s;
    }
    double disc = b * b - 4 * a * c;
    if (disc <= 0) {
        if (a < 0) s = everything();
        return s;
    }
    double sq = std::sqrt(disc);
    double q = -0.5 * (b + (b >= 0 ? sq : -sq)); // stable roots q/a and c/q
    double r0 = q / a, r1 = q != 0 ? c / q : -r0;
    double lo = std::min(r0, r1), hi = std::max(r0, r1);
    if (a > 0) {
        push(s, lo, hi);
    } else {
        push(s, -kHuge, lo);
        push(s, hi, kHuge);
    }
    return s;
}

Spans intersect(const Spans& s, const Spans& t) {
    Spans out;
    int i = 0, j = 0;
    while (i < s.count && j < t.count) {
        push(out, std::max(s.lo[i], t.lo[j]), std::min(s.hi[i], t.hi[j]));
        if (s.hi[i] < t.hi[j])
            ++i;
        else
            ++j;
    }
    return out;
}

Spans subtract(const Spans& s, const Spans& t) {
    Spans out;
    for (int i = 0; i < s.count; ++i) {
        double lo = s.lo[i];
        for (int j = 0; j < t.count && lo < s.hi[i]; ++j) {
            if (t.hi[j] <= lo || t.lo[j] >= s.hi[i]) continue;
            push(out, lo, t.lo[j]);
            lo = std::max(lo, t.hi[j]);
        }
        push(out, lo, s.hi[i]);
    }
    return out;
}

void toRuns(const Spans& spans, std::int64_t width, Runs& out) {
    out.count = 0;
    const double w = double(width);
    for (int i = 0; i < spans.count; ++i) {
        double lo = std::max(spans.lo[i], -1.0), hi = std::min(spans.hi[i], w + 1.0);
        if (hi <= lo) continue;
        // Voxel i is in [lo, hi) when lo <= i + 0.5 < hi.
        auto begin = std::max<std::int64_t>(0, std::int64_t(std::ceil(lo - 0.5)));
        auto end = std::min<std::int64_t>(width, std::int64_t(std::ceil(hi - 0.5)));
        if (end <= begin) continue;
        if (out.count && out.end[out.count - 1] >= begin) {
            out.end[out.count - 1] = std::max(out.end[out.count - 1], end);
        } else if (out.count < Runs::kMax) {
            out.begin[out.count] = begin;
            out.end[out.count] = end;
            ++out.count;
        }
    }
}

void rowLine(const Solid& s, double yc, double zc, D3& a, D3& b) {
    a = toLocal(s, {0, yc, zc});
    b = {s.rot[0].x, s.rot[1].x, s.rot[2].x};
}

void rowRuns(const Solid& s, double yc, double zc, std::int64_t width, Runs& out) {
    out.count = 0;
    if (yc < s.boxLo.y || yc > s.boxHi.y || zc < s.boxLo.z || zc > s.boxHi.z) return;
    D3 a, b;
    rowLine(s, yc, zc, a, b);
    toRuns(rowSpans(s, a, b), width, out);
    if (s.shape != Shape::Torus || std::fabs(b.z) < kTiny) return;
    // An oblique row meets a torus where a quartic changes sign: test each voxel of the
    // bounding runs (at most two runs come out: a line crosses a torus at most four times).
    Runs bound = out;
    out.count = 0;
    for (int r = 0; r < bound.count; ++r) {
        std::int64_t runStart = -1;
        for (std::int64_t i = bound.begin[r]; i <= bound.end[r]; ++i) {
            bool in = i < bound.end[r] && contains(s, {double(i) + 0.5, yc, zc});
            if (in && runStart < 0) runStart = i;
            if (!in && runStart >= 0) {
                if (out.count < Runs::kMax) {
                    out.begin[out.count] = runStart;
                    out.end[out.count] = i;
                    ++out.count;
                }
                runStart = -1;
            }
        }
    }
}

} // namespace svr::phantoms
