svr_test(core_test
    SOURCES args_test.cpp hash_test.cpp thread_pool_test.cpp volume_info_test.cpp value_window_test.cpp
    LIBS svr::core svr::volume)
