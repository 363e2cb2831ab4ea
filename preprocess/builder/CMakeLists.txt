# The octree builder: split-voxel fitting, baseline downsampling, the streaming level pipeline.
add_library(svr_builder STATIC
    data_accuracy.cpp
    downsample_rows.cpp
    octree_builder.cpp
    split_fit.cpp
    split_fit_avx2.cpp
    split_fit_geometry.cpp
    split_fit_grid.cpp)
add_library(svr::builder ALIAS svr_builder)
target_include_directories(svr_builder PUBLIC ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(svr_builder PUBLIC svr::volume svr::octree svr::store PRIVATE svr::warnings)
