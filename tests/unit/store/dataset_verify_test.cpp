// svr-preprocess verify's check (store/dataset_verify.h): a whole dataset passes with every
// brick the writer put read back; a copy with damaged bytes, a truncated copy and a folder
// that is not a dataset are refused, each saying what is wrong.
#include <gtest/gtest.h>

#include <fstream>

#include "store/dataset_verify.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

namespace fs = std::filesystem;

TEST(DatasetVerify, AWholeDatasetPassesWithEveryBrickReadBack) {
    ScratchDir scratch;
    const TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 7);
    std::int64_t calls = 0, lastTotal = 0;
    const VerifyReport r = verifyDataset(t.dir, 2, [&](std::int64_t, std::int64_t total) {
        ++calls;
        lastTotal = total;
    });
    EXPECT_TRUE(r.ok()) << r.databaseProblem << r.metadataProblem;
    EXPECT_GE(r.bricks, std::int64_t(t.bricks.size()));
    EXPECT_EQ(r.checked, r.bricks);
    EXPECT_EQ(r.brokenCount, 0);
    EXPECT_GT(r.payloadBytes, 0u);
    EXPECT_EQ(calls, r.bricks);
    EXPECT_EQ(lastTotal, r.bricks);
}

TEST(DatasetVerify, DamagedBytesInTheFileAreFound) {
    ScratchDir scratch;
    const TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 7);
    const fs::path file = fs::path(t.dir) / "bricks.db";
    const auto size = fs::file_size(file);
    {
        std::fstream f(file, std::ios::binary | std::ios::in | std::ios::out);
        for (double at : {0.3, 0.5, 0.7}) {
            f.seekp(std::streamoff(double(size) * at));
            const char junk[16] = {'s', 'v', 'r', 0x5a, 0x5a, 0x5a, 0x5a, 0x5a,
                                   0x5a, 0x5a, 0x5a, 0x5a, 0x5a, 0x5a, 0x5a, 0x5a};
            f.write(junk, sizeof junk);
        }
    }
    const VerifyReport r = verifyDataset(t.dir, 2);
    EXPECT_FALSE(r.ok());
}

TEST(DatasetVerify, ATruncatedCopyAndAFolderWithoutADatasetAreRefused) {
    ScratchDir scratch;
    const TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 7);
    const fs::path file = fs::path(t.dir) / "bricks.db";
    fs::resize_file(file, fs::file_size(file) / 2);
    const VerifyReport truncated = verifyDataset(t.dir, 2);
    EXPECT_FALSE(truncated.ok());

    fs::create_directories(scratch / "empty");
    const VerifyReport empty = verifyDataset(scratch / "empty", 1);
    EXPECT_FALSE(empty.ok());
    EXPECT_FALSE(empty.metadataProblem.empty());
    const VerifyReport missing = verifyDataset(scratch / "absent", 1);
    EXPECT_NE(missing.metadataProblem.find("is not a folder"), std::string::npos);
}

} // namespace
} // namespace svr::test
