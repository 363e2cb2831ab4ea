# What every svr client shares: camera paths and their generators, the server URL's host and
# port, the stream's binary frame,
# nearest-rank sample summaries. The bitmap font and JPEG decoding are in svr::image.
add_library(svr_client_core STATIC
    camera_path.cpp
    host_port.cpp
    latency_stats.cpp
    stream_frame.cpp)
add_library(svr::client_core ALIAS svr_client_core)
target_include_directories(svr_client_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(svr_client_core
    PUBLIC svr::core svr::image nlohmann_json::nlohmann_json
    PRIVATE svr::render svr::warnings)
