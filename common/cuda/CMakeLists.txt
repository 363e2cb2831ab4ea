# CUDA-only code (namespace svr::cuda). Built only with SVR_ENABLE_CUDA.
add_library(svr_cuda STATIC
    device_check.cu)
add_library(svr::cuda ALIAS svr_cuda)
target_link_libraries(svr_cuda PUBLIC svr::core CUDA::cudart_static PRIVATE svr::warnings)
set_target_properties(svr_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
