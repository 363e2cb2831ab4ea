# split_fit_bench: single-thread throughput of fitSplitVoxel per window kind and of splitParts.
add_executable(split_fit_bench ${CMAKE_CURRENT_LIST_DIR}/split_fit_bench.cpp)
target_link_libraries(split_fit_bench PRIVATE svr::builder)
svr_executable(split_fit_bench)
