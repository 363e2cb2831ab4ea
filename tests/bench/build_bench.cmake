# build_bench: end-to-end dataset build throughput (issue 3), against reading the source alone.
add_executable(build_bench ${CMAKE_CURRENT_LIST_DIR}/build_bench.cpp)
target_link_libraries(build_bench PRIVATE svr::commands svr::builder svr::core)
svr_executable(build_bench)
