# store_bench: write, compression and read throughput of the Berkeley DB brick store.
add_executable(store_bench ${CMAKE_CURRENT_LIST_DIR}/store_bench.cpp)
target_link_libraries(store_bench PRIVATE svr::store svr::core svr::dep_lzo)
svr_executable(store_bench)
