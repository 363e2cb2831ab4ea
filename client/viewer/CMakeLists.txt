# svr-client (SPEC §8): the window (SDL2) and the headless replay. svr_viewer holds everything
# but SDL, so the tests drive the state, the controls and the replay without a display.
add_library(svr_viewer STATIC
    camera_controls.cpp
    camera_math.cpp
    client_options.cpp
    dataset_description.cpp
    frame_decoder.cpp
    headless_replay.cpp
    replay_stats.cpp
    status_line.cpp
    stream_connection.cpp
    viewer_state.cpp)
add_library(svr::viewer ALIAS svr_viewer)
target_include_directories(svr_viewer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(svr_viewer
    PUBLIC svr::client_core svr::image svr::core svr::dep_boost nlohmann_json::nlohmann_json
    PRIVATE svr::warnings)

add_executable(svr-client
    main.cpp
    viewer_app.cpp
    window.cpp)
target_link_libraries(svr-client PRIVATE svr::viewer SDL2::SDL2)
svr_executable(svr-client)
