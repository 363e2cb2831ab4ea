# Volume readers (raw, NRRD, NIfTI-1) behind one streaming VolumeSource, and the NRRD writer.
add_library(svr_readers STATIC
    nrrd_writer.cpp)
add_library(svr::readers ALIAS svr_readers)
target_include_directories(svr_readers PUBLIC ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr_readers
    PUBLIC svr::volume svr::dep_zlib nlohmann_json::nlohmann_json
    PRIVATE svr::warnings)
