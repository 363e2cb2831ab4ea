svr_test(octree_test
    SOURCES brick_key_test.cpp split_voxel_test.cpp level_geometry_test.cpp
    LIBS svr::octree)
