// Small host-device vector math: Vec3 with the usual operators. Trivially copyable, no STL.
#pragma once

#include <cmath>

#include "core/hostdev.h"

namespace svr {

struct Vec3 {
    float x = 0.f, y = 0.f, z = 0.f;

    SVR_HOSTDEV constexpr Vec3() = default;
    SVR_HOSTDEV constexpr Vec3(float ax, float ay, float az) : x(ax), y(ay), z(az) {}
    SVR_HOSTDEV constexpr explicit Vec3(float s) : x(s), y(s), z(s) {}

    SVR_HOSTDEV float operator[](int i) const { return i == 0 ? x : (i == 1 ? y : z); }
    SVR_HOSTDEV float& operator[](int i) { return i == 0 ? x : (i == 1 ? y : z); }
};

SVR_HOSTDEV inline Vec3 operator+(Vec3 a, Vec3 b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
SVR_HOSTDEV inline Vec3 operator-(Vec3 a, Vec3 b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
SVR_HOSTDEV inline Vec3 operator-(Vec3 a) { return {-a.x, -a.y, -a.z}; }
SVR_HOSTDEV inline Vec3 operator*(Vec3 a, Vec3 b) { return {a.x * b.x, a.y * b.y, a.z * b.z}; }
SVR_HOSTDEV inline Vec3 operator/(Vec3 a, Vec3 b) { return {a.x / b.x, a.y / b.y, a.z / b.z}; }
SVR_HOSTDEV inline Vec3 operator*(Vec3 a, float s) { return {a.x * s, a.y * s, a.z * s}; }
SVR_HOSTDEV inline Vec3 operator*(float s, Vec3 a) { return {a.x * s, a.y * s, a.z * s}; }
SVR_HOSTDEV inline Vec3 operator/(Vec3 a, float s) { return {a.x / s, a.y / s, a.z / s}; }
SVR_HOSTDEV inline Vec3& operator+=(Vec3& a, Vec3 b) { a = a + b; return a; }
SVR_HOSTDEV inline Vec3& operator-=(Vec3& a, Vec3 b) { a = a - b; return a; }
SVR_HOSTDEV inline Vec3& operator*=(Vec3& a, float s) { a = a * s; return a; }

SVR_HOSTDEV inline float dot(Vec3 a, Vec3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
SVR_HOSTDEV inline Vec3 cross(Vec3 a, Vec3 b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
SVR_HOSTDEV inline float length(Vec3 a) { return sqrtf(dot(a, a)); }
// Normalises; a zero vector stays zero (callers treat it as degenerate).
SVR_HOSTDEV inline Vec3 normalize(Vec3 a) {
    float l = length(a);
    return l > 0.f ? a * (1.f / l) : Vec3();
}
SVR_HOSTDEV inline Vec3 vmin(Vec3 a, Vec3 b) { return {fminf(a.x, b.x), fminf(a.y, b.y), fminf(a.z, b.z)}; }
SVR_HOSTDEV inline Vec3 vmax(Vec3 a, Vec3 b) { return {fmaxf(a.x, b.x), fmaxf(a.y, b.y), fmaxf(a.z, b.z)}; }
SVR_HOSTDEV inline Vec3 vabs(Vec3 a) { return {fabsf(a.x), fabsf(a.y), fabsf(a.z)}; }
SVR_HOSTDEV inline float maxComponent(Vec3 a) { return fmaxf(a.x, fmaxf(a.y, a.z)); }
SVR_HOSTDEV inline float minComponent(Vec3 a) { return fminf(a.x, fminf(a.y, a.z)); }
// int(floorf(v)) and int(ceilf(v)) for |v| < 2^31: on the host a truncation and a compare
// instead of the rounding sequence floorf needs without SSE4.1.
SVR_HOSTDEV inline int floorToInt(float v) {
#if SVR_ON_DEVICE
    return int(floorf(v));
#else
    const int i = int(v);
    return v < float(i) ? i - 1 : i;
#endif
}
SVR_HOSTDEV inline int ceilToInt(float v) {
#if SVR_ON_DEVICE
    return int(ceilf(v));
#else
    const int i = int(v);
    return v > float(i) ? i + 1 : i;
#endif
}

// The smaller and the larger of two finite floats, as compares (no libm call on the host).
SVR_HOSTDEV inline float minf(float a, float b) { return a < b ? a : b; }
SVR_HOSTDEV inline float maxf(float a, float b) { return a > b ? a : b; }

// As fminf(fmaxf(v, lo), hi), NaN to lo included, in compares the host compiler inlines.
SVR_HOSTDEV inline float clampf(float v, float lo, float hi) { return v > lo ? (v < hi ? v : hi) : lo; }

} // namespace svr
