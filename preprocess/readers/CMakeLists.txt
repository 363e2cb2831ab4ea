# Volume readers (raw, NRRD, NIfTI-1) behind one streaming VolumeSource, and the NRRD writer.
add_library(svr_readers STATIC
    file_io.cpp
    layout_source.cpp
    nifti_reader.cpp
    nrrd_reader.cpp
    nrrd_writer.cpp
    open_volume.cpp)
add_library(svr::readers ALIAS svr_readers)
target_include_directories(svr_readers PUBLIC ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr_readers
    PUBLIC svr::volume svr::dep_zlib nlohmann_json::nlohmann_json
    PRIVATE svr::warnings)
