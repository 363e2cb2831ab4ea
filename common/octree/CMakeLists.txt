# The octree format: brick keys, level geometry, the split-voxel codec, decoded bricks.
add_library(svr_octree STATIC
    brick.cpp
    brick_key.cpp)
add_library(svr::octree ALIAS svr_octree)
target_link_libraries(svr_octree PUBLIC svr::core PRIVATE svr::warnings)
