// Opening what is not a usable dataset is a StoreError that says why (the watchdog's cases are
// in store_watchdog_test.cpp).
#include <gtest/gtest.h>

#include <fstream>

#include "store/bdb_database.h"
#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

std::string openError(const std::string& dir) {
    try {
        BrickStore::open(dir);
    } catch (const StoreError& e) {
        return e.what();
    }
    return "";
}

void rewriteMetadata(const std::string& dir, const store::Bytes& record) {
    store::BdbDatabase db(dir, store::BdbDatabase::Mode::Update, 1 << 20);
    ASSERT_EQ(db.put(store::metadataDbKey(), record.data(), record.size(), true), 0);
}

TEST(StoreErrors, MissingFolder) {
    ScratchDir scratch;
    std::string e = openError(scratch / "nothing");
    EXPECT_NE(e.find("nothing"), std::string::npos) << e;
    EXPECT_NE(e.find("does not exist"), std::string::npos) << e;
}

TEST(StoreErrors, NotADataset) {
    ScratchDir scratch;
    std::filesystem::create_directory(scratch / "empty");
    EXPECT_NE(openError(scratch / "empty").find("not an svr dataset"), std::string::npos);
    std::ofstream(scratch / "file") << "hello";
    EXPECT_NE(openError(scratch / "file").find("not an svr dataset"), std::string::npos);
    std::filesystem::create_directory(scratch / "junk");
    std::ofstream(scratch / "junk/bricks.db") << std::string(10000, 'x');
    std::string e = openError(scratch / "junk");
    EXPECT_NE(e.find("not a readable svr dataset"), std::string::npos) << e;
}

TEST(StoreErrors, WrongFormatVersionSaysWhich) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 31);
    const int other = kFormatVersion + 1;
    rewriteMetadata(t.dir, store::encodeMetadataRecord(t.metadata, std::uint32_t(other)));
    std::string e = openError(t.dir);
    EXPECT_NE(e.find("format version " + std::to_string(other)), std::string::npos) << e;
    EXPECT_NE(e.find("reads format version " + std::to_string(kFormatVersion)), std::string::npos) << e;
}

TEST(StoreErrors, BadMetadataChecksum) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 32);
    store::Bytes r = store::encodeMetadataRecord(t.metadata);
    r[r.size() - 3] ^= 0x01;
    rewriteMetadata(t.dir, r);
    std::string e = openError(t.dir);
    EXPECT_NE(e.find("metadata checksum mismatch"), std::string::npos) << e;
}

TEST(StoreErrors, MissingNodeIndex) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 33);
    {
        // Replace the node index record of linear level 1 with another level's.
        store::BdbDatabase db(t.dir, store::BdbDatabase::Mode::Update, 1 << 20);
        store::Bytes buf;
        std::size_t size = 0;
        ASSERT_EQ(db.get(store::nodeIndexDbKey(Method::Nearest, 0), buf, size), 0);
        ASSERT_EQ(db.put(store::nodeIndexDbKey(Method::Linear, 1), buf.data(), size, true), 0);
    }
    std::string e = openError(t.dir);
    EXPECT_NE(e.find("node index of linear level 1"), std::string::npos) << e;
}

} // namespace
} // namespace svr::test
