# render_bench: CPU backend frame times for the three methods at tau 1..16, 800x600.
add_executable(render_bench ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp
    ${PROJECT_SOURCE_DIR}/tests/unit/render/memory_provider.cpp)
target_include_directories(render_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/render
                                                ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(render_bench PRIVATE svr::render)
if(TARGET svr::store)
    target_link_libraries(render_bench PRIVATE svr::store)
    target_compile_definitions(render_bench PRIVATE SVR_BENCH_WITH_STORE=1)
endif()
svr_executable(render_bench)
