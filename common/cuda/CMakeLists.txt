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
    slot_table.cpp
    cuda_renderer.cu)
target_link_libraries(svr_cuda_render PUBLIC svr_cuda svr_render PRIVATE svr::warnings)
# Float maths of the renderer's kernels, shared with the dense baseline so benchmarks compare
# like with like. Without FMA contraction a kernel does the same float operations as the CPU
# backend, so the two agree to the bit where the maths is the same (trilinear weights, TF
# indices); that is what keeps linear rendering of labels identical on both.
option(SVR_CUDA_FMAD "Let nvcc contract multiply-adds in the renderer (faster, differs from the CPU)" OFF)
option(SVR_CUDA_FAST_POW "Specular power with the hardware __powf in the renderer" ON)
add_library(svr_cuda_math INTERFACE)
target_compile_options(svr_cuda_math INTERFACE $<$<COMPILE_LANGUAGE:CUDA>:-lineinfo>
    $<$<AND:$<COMPILE_LANGUAGE:CUDA>,$<NOT:$<BOOL:${SVR_CUDA_FMAD}>>>:--fmad=false>)
set(SVR_CUDA_MAXRREG 64 CACHE STRING "Register cap for the renderer's kernels (empty: the compiler's choice; 64 measured fastest on the H100)")
if(SVR_CUDA_MAXRREG)
    target_compile_options(svr_cuda_math INTERFACE $<$<COMPILE_LANGUAGE:CUDA>:-maxrregcount=${SVR_CUDA_MAXRREG}>)
endif()
if(SVR_CUDA_FAST_POW)
    target_compile_definitions(svr_cuda_math INTERFACE SVR_CUDA_FAST_POW=1)
endif()
target_link_libraries(svr_cuda_render PRIVATE svr_cuda_math)
