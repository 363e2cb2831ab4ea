// SVR_AVX2_CLONES: compile a hot loop twice (AVX2 and baseline) and pick one at load time.
// The pick is an ifunc resolver that runs before a sanitizer's runtime is up, and crashes under
// one, so sanitizer builds get the baseline only.
#pragma once

#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
#define SVR_AVX2_CLONES
#else
#define SVR_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#endif
