# stream_bench: a stream client's input-to-frame latency and frames/s against a running svr-server.
add_executable(stream_bench ${CMAKE_CURRENT_LIST_DIR}/stream_bench.cpp)
target_include_directories(stream_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR} ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(stream_bench PRIVATE svr::render svr::client_core svr::dep_boost nlohmann_json::nlohmann_json)
svr_executable(stream_bench)
