# svr-loadtest: concurrent stream sessions (Beast, one io_context) or HTTP renders against
# svr-server, a JSON report and a PNG chart; make-path writes client/paths/.
add_executable(svr-loadtest
    capacity.cpp
    chart.cpp
    http_mode.cpp
    main.cpp
    make_path.cpp
    options.cpp
    recorder.cpp
    report.cpp
    report_table.cpp
    runner.cpp
    stream_session.cpp)
target_include_directories(svr-loadtest PRIVATE ${PROJECT_SOURCE_DIR}/client)
target_link_libraries(svr-loadtest PRIVATE svr::client_core svr::image svr::render svr::dep_boost
                                           nlohmann_json::nlohmann_json)
svr_executable(svr-loadtest)
