svr_test(builder_test
    SOURCES
        build_atomicity_test.cpp
        build_pipeline_test.cpp
        accuracy_command_test.cpp
        data_accuracy_test.cpp
        downsample_test.cpp
        split_fit_test.cpp
        split_parts_test.cpp
    LIBS svr::builder svr::phantoms svr::readers)
add_dependencies(builder_test svr-preprocess) # the atomicity test runs the tool
