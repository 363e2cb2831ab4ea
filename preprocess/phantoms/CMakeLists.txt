# (replaced by the phantoms work)
add_library(svr_phantoms INTERFACE)
add_library(svr::phantoms ALIAS svr_phantoms)
target_link_libraries(svr_phantoms INTERFACE svr::volume svr::octree)
