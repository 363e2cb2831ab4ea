# jpeg_bench: JPEG encode time from RGBA and from YCbCr 4:2:0 planes, 800x600 and 1920x1080.
add_executable(jpeg_bench ${CMAKE_CURRENT_LIST_DIR}/jpeg_bench.cpp)
target_include_directories(jpeg_bench PRIVATE ${CMAKE_CURRENT_LIST_DIR} ${PROJECT_SOURCE_DIR}/preprocess)
target_link_libraries(jpeg_bench PRIVATE svr::render svr::image svr::builder svr::phantoms svr::store)
svr_executable(jpeg_bench)
