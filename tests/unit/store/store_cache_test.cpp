// The decoded-brick cache: bounded in bytes, LRU, counted; one read per key however many
// threads ask at once; concurrent readers get the right bricks; stores sharing one cache
// share its budget.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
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
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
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

// With the apron and the normals on, a brick is made from its neighbours, looked up through
// the same cache: the counts stay the caller's requests, and the reads show the neighbours.
TEST(StoreCache, CountsAreTheCallersRequestsNotTheNeighboursLookedUp) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 21);
    // A nearest brick of level 0, not uniform: its apron comes from its neighbours.
    std::vector<BrickKey> keys;
    for (const BrickKey& k : nonUniformKeys(t, Method::Nearest))
        if (k.level == 0) keys.push_back(k);
    ASSERT_FALSE(keys.empty());
    const BrickKey key = keys.front();
    auto store = BrickStore::open(t.dir); // apron and normals on, the default
    const StoreStats s0 = store->stats();
    store->brick(key);
    const StoreStats s1 = store->stats();
    EXPECT_EQ(s1.cacheMisses - s0.cacheMisses, 1u);
    EXPECT_EQ(s1.cacheHits - s0.cacheHits, 0u);
    store->brick(key);
    store->brick(key);
    const StoreStats s2 = store->stats();
    EXPECT_EQ(s2.cacheMisses - s0.cacheMisses, 1u);
    EXPECT_EQ(s2.cacheHits - s0.cacheHits, 2u);
    EXPECT_EQ(s2.bytesRead, s1.bytesRead) << "hits read nothing";

    // The same brick read alone: its own record only, fewer bytes than with its neighbours.
    StoreOptions alone;
    alone.shadingNormals = alone.nearestApron = false;
    auto plain = BrickStore::open(t.dir, alone);
    const std::uint64_t b0 = plain->stats().bytesRead;
    plain->brick(key);
    EXPECT_LT(plain->stats().bytesRead - b0, s1.bytesRead - s0.bytesRead)
        << "the apron's neighbours were read and counted in bytesRead";
}

TEST(StoreCache, DisabledCacheReadsEveryTime) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 22);
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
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
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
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
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.cacheBytes = 40 * 1024; // a few bricks: evictions and misses all the time
    auto store = BrickStore::open(t.dir, options);
    const StoreStats s0 = store->stats();
    std::atomic<int> wrong{0};
    std::atomic<std::uint64_t> calls{0}, overBudget{0};
    std::mutex keysMutex;
    std::set<std::uint64_t> distinct;
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            std::mt19937 rng(unsigned(100 + i));
            std::set<std::uint64_t> mine;
            for (int n = 0; n < 300; ++n) {
                const Brick& want = *all[rng() % all.size()];
                BrickKey k = want.key;
                if (!sameBrick(want, *store->brick(k))) ++wrong;
                ++calls;
                mine.insert(k.pack());
                if (rng() % 4 == 0) { // split level 0 too, derived from nearest
                    k.method = Method::Split;
                    k.level = 0;
                    k.x = k.y = k.z = 0;
                    BrickPtr b = store->brick(k);
                    if (b->key != k) ++wrong;
                    ++calls;
                    mine.insert(k.pack());
                }
                if (store->stats().bytesCached > options.cacheBytes) ++overBudget;
            }
            std::lock_guard<std::mutex> lock(keysMutex);
            distinct.insert(mine.begin(), mine.end());
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(overBudget.load(), 0u);
    const StoreStats s = store->stats();
    // Every call is one hit, one miss or one join; each distinct key missed at least once.
    EXPECT_EQ(s.cacheHits + s.cacheMisses + s.joins - s0.cacheHits - s0.cacheMisses - s0.joins,
              calls.load());
    EXPECT_GE(s.cacheMisses - s0.cacheMisses, distinct.size());
    EXPECT_GT(s.cacheHits - s0.cacheHits, 0u);
    EXPECT_LE(s.bytesCached, options.cacheBytes);
}

// Two stores on one budget: the least recently used brick goes, whichever dataset it is of.
TEST(StoreCache, SharedCacheEvictsAcrossStoresLru) {
    ScratchDir scratch;
    TestDataset ta = writeDataset(scratch / "a", {40, 33, 20}, 8, 16, 25);
    TestDataset tb = writeDataset(scratch / "b", {40, 33, 20}, 8, 16, 26);
    std::vector<BrickKey> ka = nonUniformKeys(ta, Method::Nearest);
    std::vector<BrickKey> kb = nonUniformKeys(tb, Method::Nearest);
    ASSERT_GE(std::min(ka.size(), kb.size()), 3u);
    const std::uint64_t one = sizeof(Brick) + 8 * 8 * 8 * 2; // a decoded nearest brick
    auto cache = std::make_shared<BrickCache>(3 * one);
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.cache = cache;
    options.cacheBytes = 0; // ignored when a cache is given
    auto a = BrickStore::open(ta.dir, options);
    auto b = BrickStore::open(tb.dir, options);
    EXPECT_NE(a->datasetId(), b->datasetId());
    const StoreStats a0 = a->stats(), b0 = b->stats();
    auto missesA = [&] { return a->stats().cacheMisses - a0.cacheMisses; };
    auto missesB = [&] { return b->stats().cacheMisses - b0.cacheMisses; };

    a->brick(ka[0]);
    b->brick(kb[0]);
    a->brick(ka[1]); // full: a0 b0 a1
    EXPECT_EQ(cache->bytes(), 3 * one);
    EXPECT_EQ(a->stats().bytesCached, 3 * one); // the shared total
    a->brick(ka[0]); // hit; b0 is now the least recent
    EXPECT_EQ(a->stats().cacheHits - a0.cacheHits, 1u);
    b->brick(kb[1]); // evicts b0, the other store's own brick
    EXPECT_EQ(cache->bytes(), 3 * one);
    b->brick(kb[0]);
    EXPECT_EQ(missesB(), 3u); // b0 was gone; now a1 went
    a->brick(ka[0]);
    a->brick(ka[1]);
    EXPECT_EQ(missesA(), 3u); // a0 stayed (recent), a1 was evicted
    EXPECT_EQ(a->stats().cacheHits - a0.cacheHits, 2u);
    EXPECT_LE(cache->bytes(), cache->capacityBytes());

    std::mt19937 rng(5);
    for (int i = 0; i < 300; ++i) {
        if (rng() % 2) {
            const BrickKey& k = ka[rng() % ka.size()];
            EXPECT_TRUE(sameBrick(ta.bricks.at(k.pack()), *a->brick(k)));
        } else {
            const BrickKey& k = kb[rng() % kb.size()];
            EXPECT_TRUE(sameBrick(tb.bricks.at(k.pack()), *b->brick(k)));
        }
        ASSERT_LE(cache->bytes(), cache->capacityBytes());
    }
    // A closed store's bricks leave the shared budget at once.
    a->brick(ka[0]);
    a->brick(ka[1]);
    b->brick(kb[0]); // the cache holds a0, a1, b0
    EXPECT_EQ(cache->count(), 3u);
    a.reset();
    EXPECT_EQ(cache->count(), 1u);
    EXPECT_EQ(cache->bytes(), one);
    EXPECT_EQ(b->stats().bytesCached, one);
}

TEST(StoreCache, EightThreadsOnTwoStoresSharingACache) {
    ScratchDir scratch;
    TestDataset ta = writeDataset(scratch / "a", {40, 33, 20}, 8, 16, 27);
    TestDataset tb = writeDataset(scratch / "b", {33, 40, 20}, 8, 8, 28);
    auto cache = std::make_shared<BrickCache>(60 * 1024);
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.cache = cache;
    std::shared_ptr<BrickStore> stores[2] = {BrickStore::open(ta.dir, options),
                                            BrickStore::open(tb.dir, options)};
    const TestDataset* data[2] = {&ta, &tb};
    std::vector<const Brick*> all[2];
    for (int d = 0; d < 2; ++d)
        for (const auto& [packed, b] : data[d]->bricks) all[d].push_back(&b);
    std::atomic<int> wrong{0};
    std::atomic<std::uint64_t> overBudget{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            std::mt19937 rng(unsigned(200 + i));
            for (int n = 0; n < 250; ++n) {
                const int d = int(rng() % 2);
                const Brick& want = *all[d][rng() % all[d].size()];
                if (!sameBrick(want, *stores[d]->brick(want.key))) ++wrong;
                if (cache->bytes() > cache->capacityBytes()) ++overBudget;
            }
        });
    for (auto& th : threads) th.join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(overBudget.load(), 0u);
    EXPECT_GT(stores[0]->stats().cacheHits + stores[1]->stats().cacheHits, 0u);
}

} // namespace
} // namespace svr::test
