// The read watchdog: its deadline runs from when a reader thread starts a read, so a queue of
// slow reads never times out; a read that hangs fails alone, its brick is remembered, the
// thread is replaced; only many abandoned threads fail the store.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>

#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

// Holds reads of chosen keys until released. Shared with the reader threads, which may still
// be inside hold() after the test has given up on them.
struct Gate {
    std::mutex mutex;
    std::condition_variable cv;
    bool open = false;
    std::atomic<int> held{0};

    void hold() {
        ++held;
        std::unique_lock<std::mutex> lock(mutex);
        // Bounded, so a broken test cannot hang the run: far past any timeout used here.
        cv.wait_for(lock, std::chrono::seconds(30), [&] { return open; });
    }
    void release() {
        {
            std::lock_guard<std::mutex> lock(mutex);
            open = true;
        }
        cv.notify_all();
    }
};

std::vector<BrickKey> storedKeys(const TestDataset& t) {
    std::vector<BrickKey> keys;
    for (const auto& [packed, b] : t.bricks)
        keys.push_back(b.key);
    return keys;
}

TEST(StoreWatchdog, QueuedSlowReadsDoNotTimeOut) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 61);
    std::vector<BrickKey> keys = storedKeys(t);
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.readerThreads = 1;
    options.readTimeoutMs = 150; // each read takes 30 ms; 8 callers queue up to 210 ms
    options.cacheBytes = 0;      // every call reads
    std::atomic<int> reads{0};
    options.beforeRead = [&reads](std::uint64_t) {
        ++reads;
        std::this_thread::sleep_for(std::chrono::milliseconds(30));
    };
    auto store = BrickStore::open(t.dir, options);
    const int before = reads.load();
    std::atomic<int> wrong{0}, errors{0};
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] {
            for (int n = 0; n < 5; ++n) {
                const BrickKey& k = keys[std::size_t(i * 5 + n) % keys.size()];
                try {
                    if (!sameBrick(t.bricks.at(k.pack()), *store->brick(k))) ++wrong;
                } catch (const StoreError&) {
                    ++errors;
                }
            }
        });
    for (auto& th : threads)
        th.join();
    EXPECT_EQ(errors.load(), 0);
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(reads.load() - before, 40);
    EXPECT_EQ(store->stats().timeouts, 0u);
    EXPECT_EQ(store->stats().queueTimeouts, 0u);
    EXPECT_FALSE(store->failed());
}

TEST(StoreWatchdog, HangingReadFailsOnlyItsBrick) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 62);
    std::vector<BrickKey> keys = storedKeys(t);
    const BrickKey hung = keys[keys.size() / 2];
    auto gate = std::make_shared<Gate>();
    auto hungReads = std::make_shared<std::atomic<int>>(0);
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.readerThreads = 1; // the others can only be read if the stuck thread is replaced
    options.readTimeoutMs = 200;
    options.beforeRead = [gate, hungReads, packed = hung.pack()](std::uint64_t key) {
        if (key != packed) return;
        ++*hungReads;
        gate->hold();
    };
    auto store = BrickStore::open(t.dir, options);
    try {
        store->brick(hung);
        ADD_FAILURE() << "the hanging read returned";
    } catch (const StoreError& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("did not finish within 200 ms"), std::string::npos) << what;
        EXPECT_NE(what.find(store::brickName(hung)), std::string::npos) << what;
    }
    EXPECT_FALSE(store->failed());
    EXPECT_EQ(store->stats().timeouts, 1u);
    int wrong = 0;
    for (const BrickKey& k : keys)
        if (!(k == hung) && !sameBrick(t.bricks.at(k.pack()), *store->brick(k))) ++wrong;
    EXPECT_EQ(wrong, 0);
    // Remembered: the second request is answered without another read.
    EXPECT_THROW(store->brick(hung), StoreError);
    EXPECT_EQ(hungReads->load(), 1);
    EXPECT_EQ(store->stats().timeouts, 1u);
    EXPECT_FALSE(store->failed());
    gate->release();
    store.reset(); // must not wait for or free what the abandoned thread uses
}

TEST(StoreWatchdog, TooManyAbandonedThreadsFailTheStore) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 63);
    std::vector<BrickKey> keys = storedKeys(t);
    ASSERT_GE(keys.size(), 4u);
    auto gate = std::make_shared<Gate>();
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.readerThreads = 1; // kAbandonedPerThread (2) abandoned threads fail it
    options.readTimeoutMs = 100;
    const std::uint64_t a = keys[0].pack(), b = keys[1].pack();
    options.beforeRead = [gate, a, b](std::uint64_t key) {
        if (key == a || key == b) gate->hold();
    };
    auto store = BrickStore::open(t.dir, options);
    EXPECT_THROW(store->brick(keys[0]), StoreError);
    EXPECT_FALSE(store->failed());
    EXPECT_NO_THROW(store->brick(keys[2]));
    EXPECT_THROW(store->brick(keys[1]), StoreError);
    EXPECT_TRUE(store->failed());
    EXPECT_EQ(store->stats().timeouts, 2u);
    try {
        store->brick(keys[3]);
        ADD_FAILURE() << "a failed store read a brick";
    } catch (const StoreError& e) {
        EXPECT_NE(std::string(e.what()).find("too many reads"), std::string::npos) << e.what();
    }
    gate->release();
    store.reset();
}

TEST(StoreWatchdog, QueueWaitFailsTheReadNotTheStore) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 64);
    std::vector<BrickKey> keys = storedKeys(t);
    auto gate = std::make_shared<Gate>();
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the storage layer alone: no neighbour reads
    options.readerThreads = 1;
    options.readTimeoutMs = 20000; // the held read never times out here
    options.queueTimeoutMs = 100;
    const std::uint64_t slow = keys[0].pack();
    options.beforeRead = [gate, slow](std::uint64_t key) {
        if (key == slow) gate->hold();
    };
    auto store = BrickStore::open(t.dir, options);
    std::thread holder([&] { EXPECT_NO_THROW(store->brick(keys[0])); });
    for (int i = 0; i < 10000 && gate->held.load() == 0; ++i)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    if (gate->held.load() != 1) { // never: the holder's read did not start
        gate->release();
        holder.join();
        FAIL() << "the held read did not start";
    }
    try {
        store->brick(keys[1]); // waits behind the held read
        ADD_FAILURE() << "the queued read did not give up";
    } catch (const StoreError& e) {
        EXPECT_NE(std::string(e.what()).find("no reader thread took the read"), std::string::npos)
            << e.what();
    }
    EXPECT_EQ(store->stats().queueTimeouts, 1u);
    gate->release();
    holder.join();
    // Not remembered as broken: the same brick reads once the thread is free.
    EXPECT_TRUE(sameBrick(t.bricks.at(keys[1].pack()), *store->brick(keys[1])));
    EXPECT_FALSE(store->failed());
    EXPECT_EQ(store->stats().timeouts, 0u);
}

} // namespace
} // namespace svr::test
