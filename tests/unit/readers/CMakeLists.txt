svr_test(readers_test
    SOURCES test_files.cpp
            raw_reader_test.cpp
            nrrd_reader_test.cpp
            nifti_reader_test.cpp
            bad_input_test.cpp
            nrrd_writer_test.cpp
            info_command_test.cpp
    LIBS svr::commands svr::readers svr::dep_zlib nlohmann_json::nlohmann_json)
