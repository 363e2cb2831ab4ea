# Unit and integration tests (ctest + GoogleTest), one executable per module, and benchmarks.
find_package(GTest REQUIRED)
include(GoogleTest)

# svr_test(NAME SOURCES... LIBS ...): one gtest executable per module, tests discovered by ctest.
function(svr_test name)
    cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
    add_executable(${name} ${ARG_SOURCES})
    target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support) # shared test fixtures
    target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
    svr_executable(${name})
    target_compile_definitions(${name} PRIVATE SVR_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                               SVR_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "SVR_PROGRESS=0")
endfunction()

# The evaluation metrics (tests/bench/eval) are used by unit tests and by svr-bench alike.
add_subdirectory(bench/eval)
add_subdirectory(unit)
add_subdirectory(web) # the browser viewer in headless Chromium (Node, playwright-core)
add_subdirectory(deploy) # docker/: the image, compose.yaml, the Kubernetes manifest
add_subdirectory(faults) # hostile clients: slowloris, slow reads, floods (slowhttptest, wrk)
if(SVR_BUILD_BENCH)
    add_subdirectory(bench)
endif()
