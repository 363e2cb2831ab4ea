# (replaced by the builder work)
add_library(svr_builder INTERFACE)
add_library(svr::builder ALIAS svr_builder)
target_link_libraries(svr_builder INTERFACE svr::volume svr::octree)
