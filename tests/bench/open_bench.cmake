# open_bench: BrickStore::open cold and warm, page guard against the full page scan (issue 9).
add_executable(open_bench ${CMAKE_CURRENT_LIST_DIR}/open_bench.cpp)
target_link_libraries(open_bench PRIVATE svr::store svr::core)
svr_executable(open_bench)
