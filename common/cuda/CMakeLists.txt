# CUDA-only code (namespace svr::cuda). Built only with SVR_ENABLE_CUDA.
add_library(svr_cuda STATIC
    device_check.cu)
add_library(svr::cuda ALIAS svr_cuda)
target_link_libraries(svr_cuda PUBLIC svr::core CUDA::cudart_static PRIVATE svr::warnings)
set_target_properties(svr_cuda PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)

# The CUDA render backend: device brick pool, background loader, the ray-casting kernel.
# svr_render links it and registers it in makeRenderer() (common/render/CMakeLists.txt).
add_library(svr_cuda_render STATIC
    brick_loader.cpp
    brick_pool.cpp
    cuda_renderer.cu)
target_link_libraries(svr_cuda_render PUBLIC svr_cuda svr_render PRIVATE svr::warnings)
target_compile_options(svr_cuda_render PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:-lineinfo>)
