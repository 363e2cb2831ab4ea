svr_test(render_test
    SOURCES
        memory_provider.cpp
        geometry_test.cpp
        camera_test.cpp
        transfer_function_test.cpp
        cut_test.cpp
        accumulation_test.cpp
        crack_test.cpp
        renderer_test.cpp
        macro_cells_test.cpp
        patient_view_test.cpp
        view_json_test.cpp
    LIBS svr::render)
target_include_directories(render_test PRIVATE ${PROJECT_SOURCE_DIR}/preprocess)
if(NOT SVR_ENABLE_CUDA)
    target_compile_definitions(render_test PRIVATE SVR_TEST_NO_CUDA=1)
endif()
