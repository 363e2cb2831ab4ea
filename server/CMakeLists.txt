# svr-render (offline renderer) and svr-server (HTTP API and WebSocket stream, server/net).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/render_tool/CMakeLists.txt)
    add_subdirectory(render_tool)
endif()

# The server's parts as a library, so tests and benchmarks can use them; main.cpp only wires.
# Every .cpp of net/ belongs to it: the HTTP side and the stream side grow there side by side.
file(GLOB svr_server_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/net/*.cpp)
add_library(svr_server STATIC ${svr_server_sources})
add_library(svr::server ALIAS svr_server)
target_include_directories(svr_server PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(svr_server
    PUBLIC svr::render svr::store svr::image svr::dep_boost nlohmann_json::nlohmann_json
           Threads::Threads
    PRIVATE svr::warnings)
# The CUDA backend with its options (the brick pool size) when this build has one.
if(TARGET svr_cuda_render)
    target_compile_definitions(svr_server PRIVATE SVR_WITH_CUDA_RENDERER=1)
endif()

add_executable(svr-server main.cpp)
target_link_libraries(svr-server PRIVATE svr::server)
svr_executable(svr-server)
