if(NOT TARGET svr_eval)
    add_subdirectory(${PROJECT_SOURCE_DIR}/tests/bench/eval ${CMAKE_BINARY_DIR}/tests/bench/eval)
endif()
svr_test(eval_test
    SOURCES
        colour_test.cpp
        image_metrics_test.cpp
        false_colour_test.cpp
        ray_census_test.cpp
    LIBS svr::eval svr::render)
target_include_directories(eval_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/render
                                             ${PROJECT_SOURCE_DIR}/preprocess)
target_sources(eval_test PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/render/memory_provider.cpp)
