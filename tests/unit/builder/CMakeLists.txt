svr_test(builder_test
    SOURCES
        split_fit_test.cpp
        split_parts_test.cpp
    LIBS svr::builder)
