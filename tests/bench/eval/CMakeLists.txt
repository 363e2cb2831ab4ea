# svr_eval: the evaluation's image metrics (PSNR, SSIM, CIEDE2000, silhouette, false colour)
# and the ray census behind false colour. Used by svr-bench and tested in tests/unit/eval.
add_library(svr_eval STATIC
    colour.cpp
    image_metrics.cpp
    false_colour.cpp
    ray_census.cpp)
add_library(svr::eval ALIAS svr_eval)
target_include_directories(svr_eval PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(svr_eval PUBLIC svr::render svr::core PRIVATE svr::warnings)
