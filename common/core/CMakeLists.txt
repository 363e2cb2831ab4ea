add_library(svr_core STATIC
    args.cpp
    error.cpp
    progress.cpp
    thread_pool.cpp)
add_library(svr::core ALIAS svr_core)
target_include_directories(svr_core PUBLIC ${PROJECT_SOURCE_DIR}/common)
target_link_libraries(svr_core PUBLIC Threads::Threads PRIVATE svr::warnings)
