// The dataset registry: datasets under one root by name, each opened once and shared, names
// that cannot leave the root, release hooks run once when the last holder lets go.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <thread>

#include "store/dataset_registry.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

namespace fs = std::filesystem;

struct Root {
    ScratchDir scratch;
    fs::path root = scratch.path() / "root";
    TestDataset a, b;
    Root() {
        fs::create_directories(root);
        a = writeDataset((root / "alpha").string(), {20, 12, 9}, 8, 8, 71);
        b = writeDataset((root / "beta").string(), {12, 20, 9}, 8, 16, 72);
    }
};

std::string openError(DatasetRegistry& registry, const std::string& name) {
    try {
        registry.open(name);
    } catch (const StoreError& e) {
        return e.what();
    }
    return "";
}

TEST(DatasetRegistry, NamesListsOnlyDatasets) {
    Root r;
    fs::create_directories(r.root / "empty");
    fs::create_directories(r.root / "alpha.tmp-123");
    std::ofstream(r.root / "alpha.tmp-123" / "bricks.db") << "half a build";
    std::ofstream(r.root / "notes.txt") << "hello";
    fs::create_directory_symlink(r.scratch.path(), r.root / "escape"); // holds no bricks.db
    DatasetRegistry registry(r.root.string());
    EXPECT_EQ(registry.names(), (std::vector<std::string>{"alpha", "beta"}));
}

TEST(DatasetRegistry, OpenTwiceIsTheSameObject) {
    Root r;
    DatasetRegistry registry(r.root.string());
    auto first = registry.open("alpha");
    auto second = registry.open("alpha");
    EXPECT_EQ(first.get(), second.get());
    EXPECT_EQ(first->name, "alpha");
    EXPECT_NE(registry.open("beta").get(), first.get());
    const BrickKey k = r.a.bricks.begin()->second.key;
    EXPECT_TRUE(sameBrick(served(r.a, r.a.bricks.begin()->second), *first->store->brick(k)));
}

TEST(DatasetRegistry, ARebuiltDatasetIsOpenedAgainWhileTheOldOneServesItsHolders) {
    Root r;
    DatasetRegistry registry(r.root.string());
    auto old = registry.open("alpha");
    EXPECT_EQ(old->store->volume().dims[0], 20);
    // A rebuild renames a new folder in (svr-preprocess build --overwrite).
    const TestDataset rebuilt = writeDataset((r.root / "alpha").string(), {28, 12, 9}, 8, 8, 73, true);
    auto fresh = registry.open("alpha");
    EXPECT_NE(fresh.get(), old.get());
    EXPECT_EQ(fresh->store->volume().dims[0], 28);
    EXPECT_EQ(registry.open("alpha").get(), fresh.get()); // and then the same object again
    // The old one still reads its bricks (its file is open) for whoever holds it.
    const Brick& before = r.a.bricks.begin()->second;
    EXPECT_TRUE(sameBrick(served(r.a, before), *old->store->brick(before.key)));
    const Brick& after = rebuilt.bricks.begin()->second;
    EXPECT_TRUE(sameBrick(served(rebuilt, after), *fresh->store->brick(after.key)));
}

TEST(DatasetRegistry, ARemovedDatasetIsRefusedWhileItsHoldersReadOn) {
    Root r;
    DatasetRegistry registry(r.root.string());
    auto held = registry.open("beta");
    fs::remove_all(r.root / "beta");
    EXPECT_NE(openError(registry, "beta").find("no dataset 'beta'"), std::string::npos);
    EXPECT_EQ(registry.names(), (std::vector<std::string>{"alpha"}));
    const Brick& b = r.b.bricks.rbegin()->second;
    EXPECT_TRUE(sameBrick(served(r.b, b), *held->store->brick(b.key)));
}

TEST(DatasetRegistry, ConcurrentOpensOpenOnce) {
    Root r;
    DatasetRegistry registry(r.root.string());
    std::atomic<int> released{0};
    registry.onRelease([&](const BrickProvider&) { ++released; });
    std::vector<std::shared_ptr<Dataset>> got(8);
    std::vector<std::thread> threads;
    for (int i = 0; i < 8; ++i)
        threads.emplace_back([&, i] { got[i] = registry.open("beta"); });
    for (auto& th : threads)
        th.join();
    for (const auto& d : got)
        EXPECT_EQ(d.get(), got[0].get());
    got.clear();
    registry.close("beta");
    // Had a second store been opened and dropped, its release would have run a hook too.
    EXPECT_EQ(released.load(), 1);
}

TEST(DatasetRegistry, StoresShareTheRegistrysCache) {
    Root r;
    RegistryOptions options;
    options.hostCacheBytes = 64 * 1024;
    DatasetRegistry registry(r.root.string(), options);
    auto a = registry.open("alpha");
    auto b = registry.open("beta");
    for (const auto& [packed, brick] : r.a.bricks)
        a->store->brick(brick.key);
    for (const auto& [packed, brick] : r.b.bricks)
        b->store->brick(brick.key);
    EXPECT_EQ(a->store->stats().bytesCached, registry.cache()->bytes());
    EXPECT_EQ(b->store->stats().bytesCached, registry.cache()->bytes());
    EXPECT_LE(registry.cache()->bytes(), options.hostCacheBytes);
    EXPECT_GT(registry.cache()->bytes(), 0u);
}

TEST(DatasetRegistry, BadNamesAreErrorsThatSayWhy) {
    Root r;
    fs::create_directories(r.scratch.path() / "elsewhere");
    fs::create_directory_symlink(r.scratch.path() / "elsewhere", r.root / "link-out");
    fs::create_directory_symlink(r.root / "alpha", r.root / "link-in");
    DatasetRegistry registry(r.root.string());
    const std::string nul("al\0pha", 6);
    const std::vector<std::pair<std::string, std::string>> table = {
        {"../x", "path separator"},
        {"/abs", "absolute path"},
        {"a/b", "path separator"},
        {"a\\b", "path separator"},
        {"", "empty"},
        {".", "names a folder"},
        {"..", "names a folder"},
        {nul, "NUL"},
        {std::string(256, 'x'), "longer than 255 bytes"},
        {"link-out", "outside the root"},
        {"alpha.old-77", "temporary folder"},
        {"gamma", "no dataset 'gamma' under " + r.root.string()},
    };
    for (const auto& [name, want] : table) {
        const std::string e = openError(registry, name);
        EXPECT_NE(e.find(want), std::string::npos) << "name '" << name << "': " << e;
    }
    EXPECT_EQ(openError(registry, "link-in"), ""); // a link inside the root is fine
    std::ofstream(r.root / "plain") << "not a folder";
    EXPECT_NE(openError(registry, "plain").find("not an svr dataset"), std::string::npos);
    EXPECT_THROW(DatasetRegistry((r.root / "plain").string()), StoreError);
}

TEST(DatasetRegistry, ReleaseHookRunsOnceWhenTheLastHolderLetsGo) {
    Root r;
    DatasetRegistry registry(r.root.string());
    std::atomic<int> calls{0};
    const BrickProvider* released = nullptr;
    bool storeAlive = false;
    registry.onRelease([&](const BrickProvider& p) {
        ++calls;
        released = &p;
        storeAlive = p.geometry().levelCount > 0; // the store is still usable here
    });
    std::shared_ptr<Dataset> frame = registry.open("alpha");
    const BrickProvider* store = frame->store.get();
    registry.close("alpha");
    EXPECT_EQ(calls.load(), 0);                           // the frame still holds it
    EXPECT_EQ(registry.open("alpha").get(), frame.get()); // reopened while held: the same one
    registry.close("alpha");
    registry.close("alpha"); // closing twice, or an unknown name, is harmless
    registry.close("nothing");
    EXPECT_EQ(calls.load(), 0);
    frame.reset();
    EXPECT_EQ(calls.load(), 1);
    EXPECT_EQ(released, store);
    EXPECT_TRUE(storeAlive);
    auto again = registry.open("alpha"); // a fresh store after the release
    EXPECT_EQ(calls.load(), 1);
    again.reset();
    registry.close("alpha");
    EXPECT_EQ(calls.load(), 2);
}

} // namespace
} // namespace svr::test
