# GPU tests: built wherever CUDA is enabled, run (not skipped) only where a GPU is present.
svr_test(cuda_test
    SOURCES device_check_test.cpp cuda_renderer_test.cpp slot_table_test.cpp
    LIBS svr::cuda svr_cuda_render svr::render svr::builder svr::phantoms svr::readers svr::store svr::image)
