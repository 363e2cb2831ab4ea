// The atomic build: nothing is left by a failed build, an old dataset survives a failed
// rebuild, stale temporary folders go, and an interrupted replacement is put right.
#include <gtest/gtest.h>

#include <fstream>
#include <thread>

#include <unistd.h>

#include "store/dataset_dir.h"
#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

namespace fs = std::filesystem;

constexpr long kDeadPid = 999999999; // above any pid_max: never alive

std::vector<std::string> listing(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename());
    std::sort(names.begin(), names.end());
    return names;
}

Brick someBrick(unsigned seed) {
    std::mt19937 rng(seed);
    return makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 8, BrickStyle::Random, rng);
}

TEST(DatasetWriter, DestroyedWithoutCommitLeavesNothing) {
    ScratchDir scratch;
    {
        DatasetWriter w(scratch / "ds", false);
        EXPECT_TRUE(fs::exists(w.temporaryDir()));
        w.putBrick(someBrick(1));
    }
    EXPECT_TRUE(listing(scratch.path()).empty());
}

TEST(DatasetWriter, FailedCommitLeavesNothing) {
    ScratchDir scratch;
    {
        DatasetWriter w(scratch / "ds", false);
        w.putBrick(someBrick(1));
        DatasetMetadata m = makeMetadata(makeVolume({8, 8, 8}, 8), 8);
        m.geometry.bricks[0][0] = 5; // inconsistent geometry
        EXPECT_THROW(w.commit(m), Error);
    }
    EXPECT_TRUE(listing(scratch.path()).empty());
}

TEST(DatasetWriter, ExistingDatasetNeedsOverwriteAndSurvivesAFailedRebuild) {
    ScratchDir scratch;
    TestDataset old = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 41);
    EXPECT_THROW(DatasetWriter(scratch / "ds", false), Error);
    {
        DatasetWriter w(scratch / "ds", true);
        w.putBrick(someBrick(2));
        EXPECT_THROW(w.putBrick(someBrick(2)), Error); // the same key twice
    } // destroyed: the rebuild failed
    EXPECT_EQ(listing(scratch.path()), std::vector<std::string>{"ds"});
    auto store = openAsStored(scratch / "ds");
    for (const auto& [packed, b] : old.bricks) ASSERT_TRUE(sameBrick(b, *store->brick(b.key)));
}

TEST(DatasetWriter, OverwriteReplacesTheDataset) {
    ScratchDir scratch;
    writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 42);
    TestDataset fresh = writeDataset(scratch / "ds", {30, 12, 9}, 8, 16, 43, true);
    EXPECT_EQ(listing(scratch.path()), std::vector<std::string>{"ds"});
    auto store = openAsStored(scratch / "ds");
    EXPECT_EQ(store->volume().dims[0], 30);
    for (const auto& [packed, b] : fresh.bricks) ASSERT_TRUE(sameBrick(b, *store->brick(b.key)));
}

TEST(DatasetWriter, RefusesToReplaceSomethingElse) {
    ScratchDir scratch;
    fs::create_directory(scratch / "home");
    std::ofstream(scratch / "home/notes.txt") << "keep me";
    EXPECT_THROW(DatasetWriter(scratch / "home", true), Error);
    EXPECT_TRUE(fs::exists(scratch / "home/notes.txt"));
    EXPECT_THROW(DatasetWriter(scratch / "missing/ds", false), Error);
}

TEST(DatasetWriter, StaleTemporaryFoldersAreRemoved) {
    ScratchDir scratch;
    fs::path dead = store::temporaryPath(scratch / "ds", kDeadPid);
    fs::path alive = store::temporaryPath(scratch / "ds", long(getppid())); // a live process
    fs::path other = store::temporaryPath(scratch / "other", kDeadPid);
    for (const fs::path& p : {dead, alive, other}) {
        fs::create_directories(p);
        std::ofstream(p / "bricks.db") << "half written";
    }
    writeDataset(scratch / "ds", {8, 8, 8}, 8, 8, 44);
    EXPECT_FALSE(fs::exists(dead));
    EXPECT_TRUE(fs::exists(alive)); // its build may still be running
    EXPECT_TRUE(fs::exists(other)); // another dataset's
}

TEST(DatasetWriter, InterruptedReplacementIsRestoredOnOpen) {
    ScratchDir scratch;
    TestDataset old = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 45);
    // A crash between "dir -> dir.old-PID" and "tmp -> dir" of the two-rename protocol.
    fs::rename(scratch / "ds", store::asidePath(scratch / "ds", kDeadPid));
    fs::create_directories(store::temporaryPath(scratch / "ds", kDeadPid));
    auto store = openAsStored(scratch / "ds");
    for (const auto& [packed, b] : old.bricks) ASSERT_TRUE(sameBrick(b, *store->brick(b.key)));
    EXPECT_TRUE(fs::exists(scratch / "ds/bricks.db"));
    // The next build cleans the rest up.
    writeDataset(scratch / "ds", {8, 8, 8}, 8, 8, 46, true);
    EXPECT_EQ(listing(scratch.path()), std::vector<std::string>{"ds"});
}

TEST(DatasetWriter, InterruptedReplacementIsRestoredByTheNextBuild) {
    ScratchDir scratch;
    writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 47);
    fs::rename(scratch / "ds", store::asidePath(scratch / "ds", kDeadPid));
    // The constructor puts the old dataset back, then refuses to replace it without overwrite.
    EXPECT_THROW(DatasetWriter(scratch / "ds", false), Error);
    EXPECT_EQ(listing(scratch.path()), std::vector<std::string>{"ds"});
    EXPECT_NO_THROW(BrickStore::open(scratch / "ds"));
}

TEST(DatasetWriter, TwoRenameInstallKeepsOneCompleteDataset) {
    ScratchDir scratch;
    writeDataset(scratch / "a", {20, 12, 9}, 8, 8, 48);
    TestDataset b = writeDataset(scratch / "b", {30, 12, 9}, 8, 8, 49);
    store::installDataset(scratch / "b", scratch / "a", true);
    EXPECT_EQ(listing(scratch.path()), std::vector<std::string>{"a"});
    auto store = BrickStore::open(scratch / "a");
    EXPECT_EQ(store->volume().dims[0], 30);
}

TEST(DatasetWriter, PutBrickChecksItsInput) {
    ScratchDir scratch;
    DatasetWriter w(scratch / "ds", false);
    std::mt19937 rng(5);
    Brick split0 = makeBrick({Method::Split, 1, 0, 0, 0}, 8, 8, BrickStyle::Random, rng);
    split0.key.level = 0;
    EXPECT_THROW(w.putBrick(split0), Error);
    w.putBrick(makeBrick({Method::Nearest, 0, 5, 0, 0}, 8, 8, BrickStyle::Random, rng));
    EXPECT_THROW(w.commit(makeMetadata(makeVolume({16, 8, 8}, 8), 8)), Error); // outside
}

TEST(DatasetWriter, SixteenBitValuesInAnEightBitVolumeAreRefused) {
    ScratchDir scratch;
    DatasetWriter w(scratch / "ds", false);
    std::mt19937 rng(6);
    w.putBrick(makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 16, BrickStyle::Random, rng));
    EXPECT_THROW(w.commit(makeMetadata(makeVolume({8, 8, 8}, 8), 8)), Error);
}

TEST(DatasetWriter, ParallelPutsFromManyThreads) {
    ScratchDir scratch;
    DatasetMetadata m = makeMetadata(makeVolume({64, 64, 32}, 16), 8);
    std::vector<Brick> bricks;
    std::mt19937 rng(7);
    for (std::uint32_t z = 0; z < 4; ++z)
        for (std::uint32_t y = 0; y < 8; ++y)
            for (std::uint32_t x = 0; x < 8; ++x)
                bricks.push_back(makeBrick({Method::Nearest, 0, x, y, z}, 8, 16, BrickStyle::Smooth, rng));
    {
        DatasetWriter w(scratch / "ds", false);
        std::vector<std::thread> threads;
        for (int t = 0; t < 4; ++t)
            threads.emplace_back([&, t] {
                for (std::size_t i = std::size_t(t); i < bricks.size(); i += 4) w.putBrick(bricks[i]);
            });
        for (auto& th : threads) th.join();
        EXPECT_EQ(w.bricksWritten(), bricks.size());
        w.commit(m);
    }
    auto store = openAsStored(scratch / "ds");
    for (const Brick& b : bricks) ASSERT_TRUE(sameBrick(b, *store->brick(b.key)));
}

} // namespace
} // namespace svr::test
