// Host-device ray and box primitives of the ray-casting core: RGBA colours, rays in level-0
// index space and the half-open slab test every traversal step relies on.
//
// Coordinates (written down once, here). World = millimetres in the volume frame, the volume
// spans [0, dims * spacing] (volume/volume_info.h). The core traverses in level-0 INDEX space
// (world / spacing), where brick and voxel faces are integers, but keeps the ray parameter t as
// world distance: a world ray o + t d with |d| = 1 becomes o/s + t (d/s). Segment lengths are
// therefore millimetres and anisotropic spacing needs no special case anywhere.
//
// Boxes are half-open [lo, hi) along an axis the ray does not move along, so a ray lying exactly
// on a shared brick face belongs to exactly one brick (no double counting, no crack).
#pragma once

#include <cmath>

#include "core/hostdev.h"
#include "core/vec.h"

namespace svr {

struct Rgba {
    float r = 0.f, g = 0.f, b = 0.f, a = 0.f;
};

struct Box {
    Vec3 lo, hi;
    SVR_HOSTDEV bool empty() const { return !(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z); }
};

SVR_HOSTDEV inline Box intersect(const Box& a, const Box& b) {
    return Box{vmax(a.lo, b.lo), vmin(a.hi, b.hi)};
}

// A ray in level-0 index space. Axes with |d| below kZeroDir are treated as exactly zero, so
// ±0 and denormal components cannot produce 0 * inf = NaN.
constexpr float kZeroDir = 1e-20f;
constexpr float kInfinity = 3.0e38f;

struct IndexRay {
    Vec3 o;     // origin, index units
    Vec3 d;     // direction, index units per mm
    Vec3 invD;  // 1 / d, 0 on zero axes
    int zeroMask = 0; // bit a set: d[a] is zero
    int signMask = 0; // bit a set: d[a] < 0 (front-to-back child order)

    SVR_HOSTDEV static IndexRay make(Vec3 worldOrigin, Vec3 worldDir, Vec3 invSpacing) {
        IndexRay r;
        r.o = worldOrigin * invSpacing;
        r.d = worldDir * invSpacing;
        for (int a = 0; a < 3; ++a) {
            float da = r.d[a];
            if (fabsf(da) < kZeroDir) {
                r.d[a] = 0.f;
                r.invD[a] = 0.f;
                r.zeroMask |= 1 << a;
            } else {
                r.invD[a] = 1.f / da;
                if (da < 0.f) r.signMask |= 1 << a;
            }
        }
        return r;
    }
    SVR_HOSTDEV Vec3 at(float t) const { return o + d * t; }
    SVR_HOSTDEV bool zeroAxis(int a) const { return (zeroMask >> a) & 1; }
};

// t where the ray crosses the plane x[axis] = value; the one expression used for every face,
// so two boxes sharing a face compute bit-identical exit and entry parameters.
SVR_HOSTDEV inline float crossing(const IndexRay& r, int axis, float value) {
    return (value - r.o[axis]) * r.invD[axis];
}

// Clips [t0, t1] to the box; false when nothing is left. Zero axes use the half-open test.
SVR_HOSTDEV inline bool clipToBox(const IndexRay& r, const Box& b, float& t0, float& t1) {
    for (int a = 0; a < 3; ++a) {
        if (r.zeroAxis(a)) {
            if (!(r.o[a] >= b.lo[a] && r.o[a] < b.hi[a])) return false;
            continue;
        }
        float ta = crossing(r, a, b.lo[a]);
        float tb = crossing(r, a, b.hi[a]);
        if (ta > tb) {
            float s = ta;
            ta = tb;
            tb = s;
        }
        t0 = ta > t0 ? ta : t0; // fmaxf / fminf without the libm call on the host
        t1 = tb < t1 ? tb : t1;
    }
    return t0 < t1;
}

} // namespace svr
