# svr-client: its parts without a display (camera moves, controls, state and keys, options,
# the status line, the decoder, replay stats), and the real svr-client binary against the real
# svr-server on loopback: headless replays, exit codes, and the window under Xvfb.
if(NOT TARGET svr-client)
    return() # no SDL2: client/CMakeLists.txt said so
endif()
svr_test(viewer_test
    SOURCES camera_math_test.cpp camera_controls_test.cpp viewer_state_test.cpp
            client_options_test.cpp status_line_test.cpp frame_decoder_test.cpp
            replay_stats_test.cpp stream_connection_test.cpp client_process_test.cpp
    LIBS svr::viewer svr::image svr::builder svr::phantoms svr::dep_boost nlohmann_json::nlohmann_json)
target_include_directories(viewer_test PRIVATE ${PROJECT_SOURCE_DIR}/preprocess
                                               ${PROJECT_SOURCE_DIR}/tests/unit/server)
add_dependencies(viewer_test svr-client svr-server)
