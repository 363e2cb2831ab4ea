# reader_bench: throughput of the volume readers (raw, NRRD raw/gzip, NIfTI .nii.gz).
add_executable(reader_bench
    ${CMAKE_CURRENT_LIST_DIR}/reader_bench.cpp
    ${PROJECT_SOURCE_DIR}/tests/unit/readers/test_files.cpp)
target_include_directories(reader_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/readers)
target_link_libraries(reader_bench PRIVATE svr::readers svr::dep_zlib GTest::gtest)
svr_executable(reader_bench)
