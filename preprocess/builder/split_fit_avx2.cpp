// The split fit compiled for AVX2: eight float lanes in one register instead of two. Only the
// fit's own code is under the target pragma; everything it shares with the rest of the program
// (the codec, Vec3, the grid tables, the C++ library) is included before it, so no inline
// function compiled for AVX2 can stand in for the baseline one elsewhere, and nothing here runs
// before fitSplitVoxel has checked the CPU (split_fit_kernels.h).
#include <cmath>
#include <cstring>

#include "builder/split_fit.h"
#include "builder/split_fit_geometry.h"
#include "builder/split_fit_grid.h"
#include "builder/split_fit_kernels.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define SVR_FIT_AVX2 1
#if defined(__clang__)
#pragma clang attribute push(__attribute__((target("avx2"))), apply_to = function)
#else
#pragma GCC push_options
#pragma GCC target("avx2")
#endif
#endif

#define SVR_FIT_KERNEL_NAME fitSplitVoxelAvx2
#include "builder/split_fit_kernel.h"

#if defined(SVR_FIT_AVX2)
#if defined(__clang__)
#pragma clang attribute pop
#else
#pragma GCC pop_options
#endif
#endif

namespace svr {

bool fitAvx2Available() {
#if defined(SVR_FIT_AVX2)
    __builtin_cpu_init();
    return __builtin_cpu_supports("avx2");
#else
    return false;
#endif
}

} // namespace svr
