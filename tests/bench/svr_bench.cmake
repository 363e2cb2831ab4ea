# svr-bench (SPEC §9): speed against accuracy for the three methods, the working set, charts'
# CSV. The metric library lives in tests/bench/eval (also used by tests/unit/eval).
add_executable(svr-bench ${CMAKE_CURRENT_LIST_DIR}/svr_bench.cpp)
target_include_directories(svr-bench PRIVATE ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr-bench PRIVATE svr::eval svr::render svr::store svr::builder
                                        svr::phantoms svr::readers svr::image svr::warnings)
if(TARGET svr_cuda_render)
    target_link_libraries(svr-bench PRIVATE svr_cuda_render)
endif()
svr_executable(svr-bench)
target_compile_definitions(svr-bench PRIVATE SVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
