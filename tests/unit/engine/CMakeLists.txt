# The engine under many sessions: concurrency, cancellation, broken bricks, caller-owned output.
# SVR_TEST_BACKEND=cuda runs the same cases on the GPU machine.
svr_test(engine_test
    SOURCES concurrency_test.cpp cancel_test.cpp broken_brick_test.cpp output_test.cpp
    LIBS svr::render svr::store svr::builder svr::phantoms)
target_include_directories(engine_test PRIVATE ${PROJECT_SOURCE_DIR}/preprocess)
