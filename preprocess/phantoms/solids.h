// Analytic solids (ellipsoid, box, cylinder/tube, cone, torus) that the phantoms are made of, and
// their fast voxelisation: for a row of voxels along x, the runs of voxel centres inside a solid
// are found by solving the solid's equation along the row (a quadratic, or linear bounds), so a
// slice costs a few flops per row plus a fill, never a test per voxel.
//
// Geometry is in voxel units: voxel (i,j,k) has its centre at (i+0.5, j+0.5, k+0.5). A solid
// holds its centre and a rotation whose rows are its local axes in the volume frame
// (local = rot * (p - centre)). Membership is half-open ([lo, hi) along each bound) and
// `contains` applies exactly the test the row voxeliser solves, so a voxel is inside a solid
// iff its centre is.
#pragma once

#include <array>
#include <cstdint>

namespace svr::phantoms {

struct D3 {
    double x = 0, y = 0, z = 0;
    double operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
};

inline D3 operator+(D3 a, D3 b) {
    return {a.x + b.x, a.y + b.y, a.z + b.z};
}
inline D3 operator-(D3 a, D3 b) {
    return {a.x - b.x, a.y - b.y, a.z - b.z};
}
inline D3 operator*(D3 a, double s) {
    return {a.x * s, a.y * s, a.z * s};
}
inline D3 operator*(D3 a, D3 b) {
    return {a.x * b.x, a.y * b.y, a.z * b.z};
}
inline double dot(D3 a, D3 b) {
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

// Rows are the local axes expressed in the volume frame.
using Rot = std::array<D3, 3>;

Rot identityRot();
// Rotation by Euler angles in degrees: the solid is turned about x, then y, then z.
Rot eulerRot(double degX, double degY, double degZ);
// A frame whose local z is `axis` (normalised here); used for cylinders, cones, tori, sheets.
Rot axisRot(D3 axis);

enum class Shape { Ellipsoid, Box, Cylinder, Cone, Torus };

// size, by shape:
//   Ellipsoid  semi-axes (x, y, z); `inner` in [0,1): hollow inside the same ellipsoid scaled by it
//   Box        half extents
//   Cylinder   (radius, unused, half height) along local z; `inner` = inner radius (a tube)
//   Cone       (base radius, unused, half height): base at local z = -h, apex at +h
//   Torus      (major radius, minor radius, unused) around local z
struct Solid {
    Shape shape = Shape::Box;
    D3 centre;
    Rot rot = identityRot();
    D3 size;
    double inner = 0.0;
    std::uint16_t value = 1;
    D3 boxLo, boxHi; // axis-aligned bounds of the solid in the volume frame (set by finish())
};

Solid makeEllipsoid(D3 centre, D3 semi, const Rot& rot, std::uint16_t value, double hollow = 0);
Solid makeSphere(D3 centre, double radius, std::uint16_t value);
Solid makeBox(D3 centre, D3 half, const Rot& rot, std::uint16_t value);
Solid makeCylinder(D3 centre, double radius, double halfHeight, const Rot& rot, std::uint16_t value,
                   double innerRadius = 0);
Solid makeCone(D3 centre, double baseRadius, double halfHeight, const Rot& rot,
               std::uint16_t value);
Solid makeTorus(D3 centre, double major, double minor, const Rot& rot, std::uint16_t value);

bool contains(const Solid& solid, D3 p);

// Disjoint, sorted half-open index runs [begin, end) of one row.
struct Runs {
    static constexpr int kMax = 4;
    int count = 0;
    std::int64_t begin[kMax];
    std::int64_t end[kMax];
};

// Runs of voxels i in [0, width) of the row at voxel centre (yc, zc) whose centres lie in `solid`.
void rowRuns(const Solid& solid, double yc, double zc, std::int64_t width, Runs& out);

// Continuous spans [lo, hi) of x (voxel units) along a row, before digitisation.
struct Spans {
    static constexpr int kMax = 4;
    int count = 0;
    double lo[kMax];
    double hi[kMax];
};

// {x : a x^2 + b x + c < 0} as spans (one, two, none or everything).
Spans quadraticBelowZero(double a, double b, double c);
Spans intersect(const Spans& s, const Spans& t);
Spans subtract(const Spans& s, const Spans& t);
// Index runs of voxel centres i + 0.5 in the spans, clipped to [0, width).
void toRuns(const Spans& spans, std::int64_t width, Runs& out);

// Local coordinates of the row's start (x = 0) and per unit x: local(x) = a + x * b.
void rowLine(const Solid& solid, double yc, double zc, D3& a, D3& b);

} // namespace svr::phantoms
