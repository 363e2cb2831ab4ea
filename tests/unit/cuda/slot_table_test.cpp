// The device pool's bookkeeping, host code only: runs in CI without a GPU.
#include "cuda/slot_table.h"

#include <gtest/gtest.h>

namespace svr::cuda {
namespace {

PoolKey key(std::uint64_t dataset, std::uint64_t brick) { return PoolKey{dataset, brick}; }

// Loads `k` into the table as a frame of number `frame` would.
int load(SlotTable& t, PoolKey k, std::uint64_t frame) {
    int s = t.reserve(k, frame);
    if (s >= 0) t.finishLoad(s, SlotInfo{32, 0});
    return s;
}

TEST(SlotTable, EvictsTheLeastRecentlyUsedBrick) {
    SlotTable t(3);
    int a = load(t, key(1, 10), 1), b = load(t, key(1, 11), 2), c = load(t, key(1, 12), 3);
    ASSERT_TRUE(a >= 0 && b >= 0 && c >= 0);
    EXPECT_EQ(t.acquire(key(1, 10), 4, false), a); // a is now the most recent; b the least
    EXPECT_EQ(load(t, key(1, 13), 5), b);
    EXPECT_EQ(t.acquire(key(1, 11), 5, false), -1);
    EXPECT_EQ(t.acquire(key(1, 10), 5, false), a);
    EXPECT_EQ(t.residentCount(), 3u);
}

TEST(SlotTable, NeverEvictsAPinnedBrickOrOneTheCurrentFrameWants) {
    SlotTable t(2);
    int a = load(t, key(1, 1), 1), b = load(t, key(1, 2), 1);
    EXPECT_EQ(t.acquire(key(1, 1), 2, true), a); // pinned: drawn by a frame in flight
    // b was wanted by frame 1 only: a load for frame 2 may take it, one for frame 1 may not.
    EXPECT_EQ(t.reserve(key(1, 3), 1), -1);
    int c = t.reserve(key(1, 3), 2);
    EXPECT_EQ(c, b);
    t.finishLoad(c, SlotInfo{32, 0});
    t.acquire(key(1, 3), 3, false);
    EXPECT_EQ(t.reserve(key(1, 4), 3), -1); // a pinned, c wanted by frame 3
    t.unpin(a); // a frame that just finished drawing a used it last
    EXPECT_EQ(t.reserve(key(1, 4), 4), c);
    EXPECT_EQ(t.acquire(key(1, 1), 4, false), a);
}

TEST(SlotTable, DatasetsWithTheSameBrickKeysStayApart) {
    SlotTable t(4);
    int a = load(t, key(1, 7), 1), b = load(t, key(2, 7), 1);
    EXPECT_NE(a, b);
    EXPECT_EQ(t.acquire(key(1, 7), 2, false), a);
    EXPECT_EQ(t.acquire(key(2, 7), 2, false), b);
    EXPECT_EQ(t.keyOf(b).dataset, 2u);
}

TEST(SlotTable, ForgettingADatasetFreesItsSlotsAndWaitsForPins) {
    SlotTable t(3);
    int a = load(t, key(1, 1), 1), b = load(t, key(1, 2), 1), c = load(t, key(2, 1), 1);
    EXPECT_EQ(t.acquire(key(1, 2), 2, true), b);
    t.forgetDataset(1);
    EXPECT_EQ(t.acquire(key(1, 1), 3, false), -1);
    EXPECT_EQ(t.acquire(key(1, 2), 3, false), -1); // not found, though a frame still draws it
    EXPECT_EQ(t.acquire(key(2, 1), 3, false), c);
    EXPECT_EQ(t.residentCount(), 2u);              // b stays until its frame is done
    EXPECT_EQ(load(t, key(1, 2), 3), a);           // the key loads again into a free slot
    t.unpin(b);
    EXPECT_EQ(t.residentCount(), 2u);
    EXPECT_EQ(t.acquire(key(1, 2), 4, false), a);  // the new copy is still found
}

TEST(SlotTable, ALoadingBrickIsKnownButNotResident) {
    SlotTable t(2);
    int s = t.reserve(key(1, 5), 1);
    ASSERT_GE(s, 0);
    EXPECT_TRUE(t.known(key(1, 5)));
    EXPECT_EQ(t.acquire(key(1, 5), 2, true), -1);
    EXPECT_EQ(t.reserve(key(1, 5), 2), -1);
    t.abortLoad(s);
    EXPECT_FALSE(t.known(key(1, 5)));
    EXPECT_EQ(t.reserve(key(1, 5), 2), s);
}

} // namespace
} // namespace svr::cuda
