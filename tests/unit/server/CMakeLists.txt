# The real svr-server (and svr-render) binaries on loopback ports, driven by a small Beast client.
# Every *_test.cpp here joins server_test: the HTTP and the stream tests grow side by side.
file(GLOB server_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
svr_test(server_test
    SOURCES ${server_test_sources}
    LIBS svr::server svr::client_core svr::image svr::store svr::builder svr::phantoms svr::dep_boost svr::dep_turbojpeg
         nlohmann_json::nlohmann_json)
target_include_directories(server_test PRIVATE ${PROJECT_SOURCE_DIR}/preprocess
                                               ${CMAKE_CURRENT_SOURCE_DIR})
add_dependencies(server_test svr-server svr-render svr-preprocess)
