# session_bench: S sessions on one renderer at once against one alone; one session by output kind.
add_executable(session_bench ${CMAKE_CURRENT_LIST_DIR}/session_bench.cpp)
target_include_directories(session_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR} ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(session_bench PRIVATE svr::render svr::builder svr::phantoms svr::store)
if(SVR_ENABLE_CUDA)
    target_link_libraries(session_bench PRIVATE svr_cuda_render)
    target_compile_definitions(session_bench PRIVATE SVR_BENCH_WITH_CUDA=1)
endif()
svr_executable(session_bench)
