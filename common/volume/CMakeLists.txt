add_library(svr_volume STATIC
    value_window.cpp
    volume_info.cpp
    volume_stats.cpp)
add_library(svr::volume ALIAS svr_volume)
target_link_libraries(svr_volume PUBLIC svr::core PRIVATE svr::warnings)
