svr_test(phantoms_test
    SOURCES solids_test.cpp phantom_factory_test.cpp phantom_stream_test.cpp phantom_truth_test.cpp
    LIBS svr::phantoms)

# Generation rate per phantom (a table; not a test). Lives here because tests/bench/ lists its
# benchmarks by name.
if(SVR_BUILD_BENCH)
    add_executable(phantom_bench phantom_bench.cpp)
    target_link_libraries(phantom_bench PRIVATE svr::phantoms svr::warnings)
endif()
