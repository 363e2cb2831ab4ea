#include "core/thread_pool.h"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <thread>
#include <vector>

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

TEST(ThreadPool, ConcurrentCallersEachGetAllTheirItems) {
    ThreadPool pool(3);
    constexpr int kCallers = 6, kItems = 5003;
    std::vector<std::vector<std::atomic<int>>> hits(kCallers);
    for (auto& h : hits) h = std::vector<std::atomic<int>>(kItems);
    std::vector<std::thread> callers;
    for (int c = 0; c < kCallers; ++c)
        callers.emplace_back([&, c] {
            for (int round = 0; round < 20; ++round)
                pool.parallelFor(kItems, [&](std::int64_t i) { hits[std::size_t(c)][std::size_t(i)]++; }, 7);
        });
    for (auto& t : callers) t.join();
    for (auto& h : hits)
        for (auto& n : h) ASSERT_EQ(n.load(), 20);
}

TEST(ThreadPool, AnErrorStaysWithItsOwnCall) {
    ThreadPool pool(2);
    std::atomic<bool> otherFailed{false};
    std::atomic<std::int64_t> otherSum{0};
    std::thread other([&] {
        try {
            for (int round = 0; round < 50; ++round)
                pool.parallelFor(1000, [&](std::int64_t i) { otherSum += i; });
        } catch (...) {
            otherFailed = true;
        }
    });
    for (int round = 0; round < 50; ++round)
        EXPECT_THROW(pool.parallelFor(1000, [](std::int64_t i) { if (i == 500) throw std::runtime_error("x"); }),
                     std::runtime_error);
    other.join();
    EXPECT_FALSE(otherFailed);
    EXPECT_EQ(otherSum.load(), 50 * (999 * 1000 / 2));
}

TEST(ThreadPool, AnItemMayCallParallelForAgain) {
    ThreadPool pool(2);
    std::atomic<int> inner{0};
    pool.parallelFor(8, [&](std::int64_t) { pool.parallelFor(100, [&](std::int64_t) { ++inner; }); }, 1);
    EXPECT_EQ(inner.load(), 800);
}

} // namespace svr
