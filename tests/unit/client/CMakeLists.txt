# The clients' core (camera paths, frame parsing, sample summaries, the bitmap font) and
# svr-loadtest end to end against the real svr-server on loopback (the server tests' fixture).
svr_test(client_test
    SOURCES camera_path_test.cpp host_port_test.cpp latency_stats_test.cpp loadtest_test.cpp stream_frame_test.cpp
            text_test.cpp loadtest_capacity_test.cpp ${PROJECT_SOURCE_DIR}/client/loadtest/capacity.cpp
    LIBS svr::client_core svr::image svr::render svr::server svr::builder svr::phantoms
         svr::dep_boost nlohmann_json::nlohmann_json)
target_include_directories(client_test PRIVATE ${PROJECT_SOURCE_DIR}/preprocess
                                               ${PROJECT_SOURCE_DIR}/client
                                               ${PROJECT_SOURCE_DIR}/tests/unit/server)
add_dependencies(client_test svr-loadtest svr-server)
