# (replaced by the readers work)
add_library(svr_readers INTERFACE)
add_library(svr::readers ALIAS svr_readers)
target_link_libraries(svr_readers INTERFACE svr::volume svr::octree)
