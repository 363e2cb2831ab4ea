# PNG (libpng) and JPEG (libjpeg-turbo) encoding and decoding of frames; a bitmap font for labels.
add_library(svr_image STATIC
    image.cpp
    text.cpp)
add_library(svr::image ALIAS svr_image)
target_link_libraries(svr_image
    PUBLIC svr::core
    PRIVATE svr::dep_png svr::dep_turbojpeg svr::warnings)
