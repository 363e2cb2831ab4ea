// Eight float lanes for the split fit's passes (private to split_fit*.cpp): one AVX register
// where SVR_FIT_AVX2 is defined (code under an AVX2 target pragma), else two SSE registers.
// Both give the same per-lane IEEE operations in the same lane order (no FMA contraction), so
// a fit compiled either way returns the same bits (split_fit_test.cpp checks it).
#pragma once

#include <cstring>

#if defined(__SSE2__)
#include <immintrin.h>
#endif

namespace svr {
namespace fitlanes {
// The two variants are different types under one name: an inline namespace per variant keeps
// translation units compiled with and without AVX2 from sharing (ODR-merging) their functions.
#if defined(SVR_FIT_AVX2)
inline namespace avx2 {
#else
inline namespace sse2 {
#endif

constexpr int kLanes = 8;

#if defined(SVR_FIT_AVX2)

typedef float VF __attribute__((vector_size(32)));
typedef int VI __attribute__((vector_size(32)));

inline VF splat(float s) {
    return VF{} + s;
}
inline VI splatInt(int s) {
    return VI{} + s;
}
inline VF when(VI mask, VF v) {
    return mask ? v : VF{};
}
inline VF select(VI mask, VF a, VF b) {
    return mask ? a : b;
}
inline VI toInt(VF v) {
    return __builtin_convertvector(v, VI);
}
inline float lane(VF v, int l) {
    return v[l];
}
// Lane l gets lane l + k (k = 1, 2, 4), zeros past the end.
inline VF shiftDown1(VF v) {
    return __builtin_shuffle(v, VF{}, VI{1, 2, 3, 4, 5, 6, 7, 8});
}
inline VF shiftDown2(VF v) {
    return __builtin_shuffle(v, VF{}, VI{2, 3, 4, 5, 6, 7, 8, 8});
}
inline VF shiftDown4(VF v) {
    return __builtin_shuffle(v, VF{}, VI{4, 5, 6, 7, 8, 8, 8, 8});
}
// Bit l set where lane l of the mask is set.
inline int movemask(VI m) {
    return _mm256_movemask_ps(_mm256_castsi256_ps((__m256i)m));
}

#else

typedef float F4 __attribute__((vector_size(16)));
typedef int I4 __attribute__((vector_size(16)));

struct VI {
    I4 a, b;
};
struct VF {
    F4 a, b;
};

inline VF operator+(VF x, VF y) {
    return {x.a + y.a, x.b + y.b};
}
inline VF operator-(VF x, VF y) {
    return {x.a - y.a, x.b - y.b};
}
inline VF operator*(VF x, VF y) {
    return {x.a * y.a, x.b * y.b};
}
inline VF operator-(VF x) {
    return {-x.a, -x.b};
}
inline VF operator+(VF x, float s) {
    return {x.a + s, x.b + s};
}
inline VF& operator+=(VF& x, VF y) {
    return x = x + y;
}
inline VF& operator-=(VF& x, VF y) {
    return x = x - y;
}
inline VI operator<(VF x, VF y) {
    return {x.a < y.a, x.b < y.b};
}
inline VI operator>(VF x, VF y) {
    return {x.a > y.a, x.b > y.b};
}
inline VI operator==(VF x, VF y) {
    return {x.a == y.a, x.b == y.b};
}
inline VI operator&(VI x, VI y) {
    return {x.a & y.a, x.b & y.b};
}
inline VI operator+(VI x, VI y) {
    return {x.a + y.a, x.b + y.b};
}
inline VI operator&(VI x, int m) {
    return {x.a & m, x.b & m};
}
inline VI operator|(VI x, VI y) {
    return {x.a | y.a, x.b | y.b};
}

inline VF splat(float s) {
    return {F4{} + s, F4{} + s};
}
inline VI splatInt(int s) {
    return {I4{} + s, I4{} + s};
}
inline VF when(VI mask, VF v) {
    return {mask.a ? v.a : F4{}, mask.b ? v.b : F4{}};
}
inline VF select(VI mask, VF x, VF y) {
    return {mask.a ? x.a : y.a, mask.b ? x.b : y.b};
}
inline VI toInt(VF v) {
    return {__builtin_convertvector(v.a, I4), __builtin_convertvector(v.b, I4)};
}
inline float lane(VF v, int l) {
    return l < 4 ? v.a[l] : v.b[l - 4];
}
inline VF shiftDown1(VF v) {
    return {__builtin_shuffle(v.a, v.b, I4{1, 2, 3, 4}),
            __builtin_shuffle(v.b, F4{}, I4{1, 2, 3, 4})};
}
inline VF shiftDown2(VF v) {
    return {__builtin_shuffle(v.a, v.b, I4{2, 3, 4, 5}),
            __builtin_shuffle(v.b, F4{}, I4{2, 3, 4, 5})};
}
inline VF shiftDown4(VF v) {
    return {v.b, F4{}};
}
inline int movemask(VI m) {
#if defined(__SSE2__)
    return _mm_movemask_ps(_mm_castsi128_ps((__m128i)m.a)) |
           (_mm_movemask_ps(_mm_castsi128_ps((__m128i)m.b)) << 4);
#else
    int bits = 0;
    for (int l = 0; l < 4; ++l)
        bits |= (m.a[l] & 1) << l | (m.b[l] & 1) << (l + 4);
    return bits;
#endif
}

#endif

inline VF load8(const float* p) {
    VF v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
inline void store8(float* p, VF v) {
    std::memcpy(p, &v, sizeof v);
}
inline VF vabs8(VF v) {
    VI bits;
    std::memcpy(&bits, &v, sizeof bits);
    bits = bits & 0x7fffffff;
    std::memcpy(&v, &bits, sizeof v);
    return v;
}
// The lanes' sum, always in this order.
inline float sum8(VF v) {
    return ((lane(v, 0) + lane(v, 1)) + (lane(v, 2) + lane(v, 3))) +
           ((lane(v, 4) + lane(v, 5)) + (lane(v, 6) + lane(v, 7)));
}

} // namespace avx2 / sse2
} // namespace fitlanes
} // namespace svr
