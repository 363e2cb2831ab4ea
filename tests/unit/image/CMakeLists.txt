svr_test(image_test
    SOURCES image_test.cpp
    LIBS svr::image svr::render svr::dep_turbojpeg)
