#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

namespace svr {

TEST(ThreadPool, EveryItemRunsExactlyOnce) {
    ThreadPool pool(3);
    std::vector<std::atomic<int>> hits(10007);
    for (int round = 0; round < 5; ++round)
        pool.parallelFor(std::int64_t(hits.size()), [&](std::int64_t i) { hits[std::size_t(i)]++; });
    for (auto& h : hits) ASSERT_EQ(h.load(), 5);
}

TEST(ThreadPool, RethrowsTheFirstError) {
    ThreadPool pool(2);
    EXPECT_THROW(pool.parallelFor(100, [](std::int64_t i) { if (i == 42) throw std::runtime_error("x"); }),
                 std::runtime_error);
    int sum = 0;
    pool.parallelFor(10, [&](std::int64_t) {}, 1); // still usable afterwards
    (void)sum;
}

} // namespace svr
