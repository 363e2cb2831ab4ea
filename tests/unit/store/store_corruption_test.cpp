// A damaged database never crashes the reader and never yields a wrong brick: random byte
// flips, zeroed and swapped pages and truncation all end in identical bricks or StoreError.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <fstream>

#include "store/bdb_database.h"
#include "store/page_guard.h"
#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

namespace fs = std::filesystem;

struct Outcome {
    bool openFailed = false;
    int identical = 0, errors = 0, wrong = 0;
    bool timedOut = false;
    std::uint64_t reopens = 0;
};

std::vector<char> readFile(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), {});
}

// A new file (a new inode) each time: a reader thread abandoned by the watchdog in an earlier
// trial keeps reading the file it opened, and datasets are never rewritten in place.
void writeFile(const fs::path& p, const std::vector<char>& bytes) {
    fs::path fresh = p.string() + ".new";
    {
        std::ofstream out(fresh, std::ios::binary | std::ios::trunc);
        out.write(bytes.data(), std::streamsize(bytes.size()));
    }
    fs::rename(fresh, p);
}

// Opens the damaged copy and reads every brick, split level 0 included.
Outcome readAll(const std::string& dir, const TestDataset& t, StoreOptions options = {}) {
    Outcome o;
    options.cacheBytes = 0;
    options.shadingNormals = options.nearestApron = false; // damage to each brick alone, as stored
    options.readerThreads = 1;
    options.dbCacheBytes = 1 << 20;
    std::shared_ptr<BrickStore> store;
    try {
        store = BrickStore::open(dir, options);
    } catch (const StoreError&) {
        o.openFailed = true;
        return o;
    }
    for (const auto& [packed, want] : t.bricks) {
        std::vector<BrickKey> keys{want.key};
        if (want.key.method == Method::Nearest && want.key.level == 0) {
            BrickKey s = want.key;
            s.method = Method::Split;
            keys.push_back(s);
        }
        for (const BrickKey& k : keys) {
            try {
                BrickPtr got = store->brick(k);
                bool same = k.method == want.key.method
                                ? sameBrick(want, *got)
                                : (got->key == k && expandValues(want).size() == expandSplit(*got).size());
                if (same && k.method != want.key.method) {
                    auto v = expandValues(want);
                    auto s = expandSplit(*got);
                    for (std::size_t i = 0; i < v.size(); ++i)
                        same = same && s[i].front == v[i] && s[i].back == v[i] && s[i].plane == 0;
                }
                (same ? o.identical : o.wrong)++;
            } catch (const StoreError&) {
                ++o.errors;
            }
        }
    }
    o.timedOut = store->stats().timeouts > 0;
    o.reopens = store->stats().reopens;
    return o;
}

class StoreCorruption : public ::testing::Test {
protected:
    static void SetUpTestSuite() {
        sScratch = new ScratchDir();
        sData = new TestDataset(writeDataset(*sScratch / "ds", {24, 24, 16}, 8, 16, 51));
        sOriginal = new std::vector<char>(readFile(fs::path(sData->dir) / store::kDatabaseFile));
    }
    static void TearDownTestSuite() {
        delete sOriginal;
        delete sData;
        delete sScratch;
    }
    // A copy of the dataset with `damage` applied to its bricks.db.
    Outcome trial(const std::vector<char>& damaged, StoreOptions options = {}) {
        fs::path dir = fs::path(*sScratch / "trial");
        fs::create_directories(dir);
        writeFile(dir / store::kDatabaseFile, damaged);
        return readAll(dir.string(), *sData, options);
    }
    static int trials() {
        const char* env = std::getenv("SVR_CORRUPTION_TRIALS");
        return env ? std::atoi(env) : 300;
    }

    static ScratchDir* sScratch;
    static TestDataset* sData;
    static std::vector<char>* sOriginal;
};
ScratchDir* StoreCorruption::sScratch = nullptr;
TestDataset* StoreCorruption::sData = nullptr;
std::vector<char>* StoreCorruption::sOriginal = nullptr;

TEST_F(StoreCorruption, UndamagedCopyReadsBack) {
    Outcome o = trial(*sOriginal);
    EXPECT_FALSE(o.openFailed);
    EXPECT_EQ(o.errors, 0);
    EXPECT_EQ(o.wrong, 0);
    int reads = 0; // every stored brick, and split level 0 from each nearest level-0 brick
    for (const auto& [packed, b] : sData->bricks)
        reads += b.key.method == Method::Nearest && b.key.level == 0 ? 2 : 1;
    EXPECT_EQ(o.identical, reads);
}

TEST_F(StoreCorruption, RandomByteFlips) {
    std::mt19937 rng(52);
    int openFailed = 0, damagedTrials = 0, timeouts = 0;
    std::uint64_t reopens = 0;
    for (int t = 0; t < trials(); ++t) {
        std::vector<char> d = *sOriginal;
        const int flips = 1 + int(rng() % 8);
        for (int f = 0; f < flips; ++f)
            d[rng() % d.size()] ^= char(1 + rng() % 255);
        Outcome o = trial(d);
        ASSERT_EQ(o.wrong, 0) << "trial " << t << " returned a wrong brick";
        openFailed += o.openFailed;
        damagedTrials += o.errors > 0;
        timeouts += o.timedOut;
        reopens += o.reopens;
    }
    // Every page carries a checksum, so most damage is seen; print the split for the record.
    std::printf("  %d trials: %d failed to open, %d had unreadable bricks, %d read timeouts, "
                "%llu environment reopens\n",
                trials(), openFailed, damagedTrials, timeouts, (unsigned long long)reopens);
    EXPECT_GT(reopens, 0u); // a bad page panics the environment; the store reopened it
    EXPECT_GT(openFailed + damagedTrials, trials() / 2);
}

// Berkeley DB skips the checksum of a page whose LSN, number and type are zero, and loops on
// or overreads such a page; the page guard must see every one before Berkeley DB reads it.
TEST_F(StoreCorruption, ZeroedAndSwappedPages) {
    const std::size_t page = WriterOptions{}.pageSize;
    const std::size_t pages = sOriginal->size() / page;
    ASSERT_GE(pages, 4u);
    StoreOptions scan;
    scan.scanPages = true;
    for (std::size_t p = 0; p < pages; ++p) {
        const auto at = std::ptrdiff_t(p * page);
        std::vector<char> d = *sOriginal;
        std::fill(d.begin() + at, d.begin() + at + std::ptrdiff_t(page), 0);
        Outcome zeroed = trial(d);
        ASSERT_EQ(zeroed.wrong, 0) << "zeroed page " << p;
        EXPECT_TRUE(zeroed.openFailed || zeroed.errors > 0) << "zeroed page " << p << " unseen";
        EXPECT_FALSE(zeroed.timedOut) << "zeroed page " << p << " reached Berkeley DB";
        EXPECT_TRUE(trial(d, scan).openFailed) << "zeroed page " << p << " passed the full scan";
        // Only the header zeroed: the same hole to Berkeley DB, not an all-zero page.
        std::vector<char> h = *sOriginal;
        std::fill(h.begin() + at, h.begin() + at + 32, 0);
        Outcome header = trial(h);
        ASSERT_EQ(header.wrong, 0) << "zeroed header of page " << p;
        EXPECT_TRUE(header.openFailed || header.errors > 0) << "zeroed header " << p << " unseen";
        EXPECT_FALSE(header.timedOut) << "zeroed header of page " << p << " reached Berkeley DB";
        for (std::size_t q : {(p + 1) % pages, (p * 7 + 3) % pages}) {
            if (q == p) continue;
            std::vector<char> s = *sOriginal;
            std::swap_ranges(s.begin() + at, s.begin() + at + std::ptrdiff_t(page),
                             s.begin() + std::ptrdiff_t(q * page));
            ASSERT_EQ(trial(s).wrong, 0) << "swapped pages " << p << " and " << q;
        }
    }
}

TEST_F(StoreCorruption, GuardPassesEveryRecordOfAnUndamagedFile) {
    const fs::path file = fs::path(sData->dir) / store::kDatabaseFile;
    store::PageGuard guard(file);
    EXPECT_NO_THROW(guard.scanAll());
    store::BdbDatabase db(sData->dir, store::BdbDatabase::Mode::ReadOnly, 1 << 20);
    int records = 0;
    std::string first;
    db.forEach([&](const std::uint8_t* k, std::size_t ks, const std::uint8_t*, std::size_t) {
        store::DbKey key{};
        std::copy(k, k + std::min(ks, key.size()), key.begin());
        const std::string why = guard.check(key);
        if (!why.empty() && first.empty()) first = why;
        ++records;
        return true;
    });
    EXPECT_EQ(first, "");
    int indexes = 0;
    for (int m = 0; m < kMethodCount; ++m)
        for (int l = 0; l < sData->metadata.geometry.levelCount; ++l)
            indexes += store::hasNodeIndex(Method(m), l);
    EXPECT_EQ(records, int(sData->bricks.size()) + 1 + indexes); // bricks, metadata, indexes
    // Keys that are not there walk to a leaf and stop: not an error.
    EXPECT_EQ(guard.check(store::brickDbKey({Method::Split, 0, 0, 0, 0})), "");
}

TEST_F(StoreCorruption, TruncatedFileIsAnErrorNotAHang) {
    for (double keep : {0.0, 0.01, 0.25, 0.5, 0.75, 0.9, 0.99}) {
        std::vector<char> d = *sOriginal;
        d.resize(std::size_t(double(d.size()) * keep));
        Outcome o = trial(d);
        EXPECT_EQ(o.wrong, 0) << keep;
        EXPECT_TRUE(o.openFailed || o.errors > 0) << "truncation to " << keep << " went unnoticed";
    }
}

} // namespace
} // namespace svr::test
