// The decoded-brick cache: bounded in bytes, LRU, counted; one read per key however many
// threads ask at once; concurrent readers get the right bricks.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

std::vector<BrickKey> nonUniformKeys(const TestDataset& t, Method method) {
    std::vector<BrickKey> keys;
    for (const auto& [packed, b] : t.bricks)
        if (b.key.method == method && !expectedNode(b).uniform()) keys.push_back(b.key);
    return keys;
}

TEST(StoreCache, BoundedLruWithCounts) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 21);
    std::vector<BrickKey> keys = nonUniformKeys(t, Method::Nearest);
    ASSERT_GE(keys.size(), 10u);
    const std::uint64_t one = sizeof(Brick) + 8 * 8 * 8 * 2; // a decoded nearest brick
    StoreOptions options;
    options.cacheBytes = 3 * one;
    auto store = BrickStore::open(t.dir, options);
    StoreStats s0 = store->stats();

    for (int i = 0; i < 3; ++i) store->brick(keys[i]);
    EXPECT_EQ(store->stats().cacheMisses - s0.cacheMisses, 3u);
    EXPECT_EQ(store->stats().bytesCached, 3 * one);
    store->brick(keys[0]); // hit; 0 is now the most recent
    EXPECT_EQ(store->stats().cacheHits - s0.cacheHits, 1u);
    store->brick(keys[3]); // evicts 1, the least recent
    EXPECT_EQ(store->stats().bytesCached, 3 * one);
    store->brick(keys[0]);
    store->brick(keys[2]);
    EXPECT_EQ(store->stats().cacheHits - s0.cacheHits, 3u);
    store->brick(keys[1]); // was evicted
    EXPECT_EQ(store->stats().cacheMisses - s0.cacheMisses, 5u);

    std::mt19937 rng(3);
    for (int i = 0; i < 200; ++i) {
        store->brick(keys[rng() % keys.size()]);
        ASSERT_LE(store->stats().bytesCached, options.cacheBytes);
    }
    StoreStats s = store->stats();
    EXPECT_EQ(s.cacheHits + s.cacheMisses + s.joins - s0.cacheHits - s0.cacheMisses, 208u);
    EXPECT_GT(s.bytesRead, s0.bytesRead);
}

TEST(StoreCache, DisabledCacheReadsEveryTime) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 22);
    StoreOptions options;
    options.cacheBytes = 0;
    auto store = BrickStore::open(t.dir, options);
    BrickKey k = t.bricks.begin()->second.key;
    StoreStats s0 = store->stats();
    for (int i = 0; i < 5; ++i) store->brick(k);
    EXPECT_EQ(store->stats().cacheMisses - s0.cacheMisses, 5u);
    EXPECT_EQ(store->stats().bytesCached, 0u);
}

TEST(StoreCache, ConcurrentRequestsForOneKeyReadOnce) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 23);
    BrickKey key = nonUniformKeys(t, Method::Linear).front();
    std::atomic<int> reads{0};
    StoreOptions options;
    options.beforeRead = [&](std::uint64_t packed) {
        if (packed == key.pack()) {
            ++reads;
            std::this_thread::sleep_for(std::chrono::milliseconds(100)); // all threads arrive
        }
    };
    auto store = BrickStore::open(t.dir, options);
    StoreStats s0 = store->stats();
    std::vector<BrickPtr> got(8);
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i) threads.emplace_back([&, i] { got[i] = store->brick(key); });
    for (auto& th : threads) th.join();
    EXPECT_EQ(reads.load(), 1);
    StoreStats s = store->stats();
    EXPECT_EQ(s.cacheMisses - s0.cacheMisses, 1u);
    EXPECT_EQ(s.joins + s.cacheHits - s0.cacheHits, 7u);
    for (auto& b : got) EXPECT_EQ(b.get(), got[0].get());
    EXPECT_TRUE(sameBrick(t.bricks.at(key.pack()), *got[0]));
}

TEST(StoreCache, EightThreadsReadRandomBricks) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 24);
    std::vector<const Brick*> all;
    for (const auto& [packed, b] : t.bricks) all.push_back(&b);
    StoreOptions options;
    options.cacheBytes = 40 * 1024; // a few bricks: evictions and misses all the time
    auto store = BrickStore::open(t.dir, options);
    std::atomic<int> wrong{0}, done{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            std::mt19937 rng(unsigned(100 + i));
            for (int n = 0; n < 300; ++n) {
                const Brick& want = *all[rng() % all.size()];
                BrickKey k = want.key;
                if (!sameBrick(want, *store->brick(k))) ++wrong;
                if (rng() % 4 == 0) { // split level 0 too, derived from nearest
                    k.method = Method::Split;
                    k.level = 0;
                    k.x = k.y = k.z = 0;
                    BrickPtr b = store->brick(k);
                    if (b->key != k) ++wrong;
                }
                ++done;
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(done.load(), 2400);
    EXPECT_LE(store->stats().bytesCached, options.cacheBytes);
}

} // namespace
} // namespace svr::test
