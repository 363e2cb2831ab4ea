# svr-render: one frame of a dataset to PNG, stats as JSON on stdout.
add_executable(svr-render main.cpp)
target_link_libraries(svr-render PRIVATE svr::render svr::image svr::store)
svr_executable(svr-render)
