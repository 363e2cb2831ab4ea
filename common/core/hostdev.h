// The one macro that marks functions shared by the CPU backend and the CUDA kernels.
#pragma once

#if defined(__CUDACC__)
#define SVR_HOSTDEV __host__ __device__
#define SVR_DEVICE_CODE 1
#else
#define SVR_HOSTDEV
#define SVR_DEVICE_CODE 0
#endif

#if defined(__CUDA_ARCH__)
#define SVR_ON_DEVICE 1
#else
#define SVR_ON_DEVICE 0
#endif
