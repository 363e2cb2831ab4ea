# gpu_render_bench: the CUDA backend against the dense 3-D texture baseline (CUDA builds only).
if(SVR_ENABLE_CUDA)
    add_executable(gpu_render_bench ${CMAKE_CURRENT_LIST_DIR}/gpu_render_bench.cpp
        ${CMAKE_CURRENT_LIST_DIR}/dense_baseline.cu)
    target_include_directories(gpu_render_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR})
    target_link_libraries(gpu_render_bench PRIVATE svr_cuda_render svr::render svr::builder svr::phantoms svr::store svr_cuda_math)
    svr_executable(gpu_render_bench)
endif()
