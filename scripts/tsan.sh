#!/usr/bin/env bash
# The concurrent tests under ThreadSanitizer: the thread pool, the engine's many sessions,
# cancellation and broken bricks, the store's cache, watchdog and registry, and the builder (its
# row jobs on the pool, the page writer beside the puts, the read-back cursors) (preset tsan).
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset tsan >/dev/null
cmake --build build-tsan -j"$(nproc)" --target core_test engine_test store_test builder_test
# Berkeley DB's own mutexes (not instrumented) take locks in an order TSan reports as a possible
# deadlock on the writer path; data races are still reported and fail the run.
export TSAN_OPTIONS="detect_deadlocks=0 halt_on_error=1 exitcode=66"
export SVR_PROGRESS=0
build-tsan/bin/core_test --gtest_brief=1
build-tsan/bin/engine_test --gtest_brief=1
build-tsan/bin/store_test --gtest_brief=1 --gtest_filter='StoreCache*:*Watchdog*:*Registry*:*Concurrent*'
build-tsan/bin/builder_test --gtest_brief=1 --gtest_filter='BuildPipeline.*'
echo "ThreadSanitizer: no data race in the concurrent tests"
