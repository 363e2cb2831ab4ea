svr_test(store_test
    SOURCES store_test_util.cpp brick_codec_test.cpp metadata_test.cpp store_roundtrip_test.cpp
            store_cache_test.cpp store_errors_test.cpp store_watchdog_test.cpp
            dataset_writer_test.cpp dataset_registry_test.cpp
            store_corruption_test.cpp dataset_verify_test.cpp
    LIBS svr::store svr::dep_bdb)
