// CUDA error checking: every runtime call is wrapped, and a failure throws with the file, line,
// the expression and cudaGetErrorString. Servers catch it; nothing calls exit().
#pragma once

#include <cuda_runtime.h>

#include <stdexcept>
#include <string>

namespace svr::cuda {

class CudaError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

[[noreturn]] inline void throwCudaError(cudaError_t code, const char* expr, const char* file, int line) {
    throw CudaError(std::string(file) + ":" + std::to_string(line) + ": " + expr + " failed: " +
                    cudaGetErrorString(code));
}

} // namespace svr::cuda

#define SVR_CUDA_CHECK(expr)                                                                       \
    do {                                                                                           \
        cudaError_t svr_cuda_result_ = (expr);                                                     \
        if (svr_cuda_result_ != cudaSuccess)                                                       \
            ::svr::cuda::throwCudaError(svr_cuda_result_, #expr, __FILE__, __LINE__);              \
    } while (0)

// After every kernel launch: launch errors now, execution errors at the next synchronisation.
#define SVR_CUDA_CHECK_LAUNCH() SVR_CUDA_CHECK(cudaGetLastError())
