// svr-preprocess info: JSON fields and the --summary line, from one streaming statistics pass.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "commands/commands.h"
#include "core/error.h"
#include "test_files.h"

namespace svr {
namespace {

std::string runInfo(std::vector<std::string> args) {
    args.insert(args.begin(), "info");
    std::vector<const char*> argv;
    for (const auto& a : args)
        argv.push_back(a.c_str());
    ::testing::internal::CaptureStdout();
    int rc = 1;
    try {
        rc = preprocess::infoCommand(int(argv.size()), argv.data());
    } catch (...) {
        ::testing::internal::GetCapturedStdout();
        throw;
    }
    EXPECT_EQ(rc, 0);
    return ::testing::internal::GetCapturedStdout();
}

// A small CT-like raw file: int16 big-endian, air -1000 with a block of bone 1500.
std::string writeCt(const test::TempFolder& dir) {
    std::vector<std::int16_t> v(8 * 6 * 4, -1000);
    for (int i = 0; i < 20; ++i)
        v[std::size_t(i * 5)] = 1500;
    const std::string path = dir.file("head.raw");
    test::writeFile(path, test::encode(v, true));
    return path;
}

TEST(InfoCommand, JsonDescribesARawVolume) {
    test::TempFolder dir;
    const std::string path = writeCt(dir);
    auto j = nlohmann::json::parse(
        runInfo({path, "--raw-dims", "8x6x4", "--raw-type", "int16", "--raw-endian", "big",
                 "--raw-spacing", "0.5,0.5,2", "--unit", "HU"}));
    EXPECT_EQ(j["format"], "raw");
    EXPECT_EQ(j["dims"], nlohmann::json({8, 6, 4}));
    EXPECT_EQ(j["sourceType"], "int16");
    EXPECT_EQ(j["byteOrder"], "big");
    EXPECT_EQ(j["spacingMm"], nlohmann::json({0.5, 0.5, 2.0}));
    EXPECT_EQ(j["kind"], "scalar");
    EXPECT_EQ(j["storedBits"], 16);
    EXPECT_DOUBLE_EQ(j["range"]["min"].get<double>(), -1000.0);
    EXPECT_DOUBLE_EQ(j["range"]["max"].get<double>(), 1500.0);
    EXPECT_EQ(j["unit"], "HU");
    EXPECT_EQ(j["voxels"], 192);
    EXPECT_NEAR(j["mean"].get<double>(), (172 * -1000.0 + 20 * 1500.0) / 192, 1e-6);
    EXPECT_DOUBLE_EQ(j["histogram"]["p1"].get<double>(), -1000.0);
    EXPECT_DOUBLE_EQ(j["histogram"]["p99"].get<double>(), 1500.0);
    std::uint64_t total = 0;
    for (auto c : j["histogram"]["counts"])
        total += c.get<std::uint64_t>();
    EXPECT_EQ(total, 192u);
}

TEST(InfoCommand, SummaryNamesLabels) {
    test::TempFolder dir;
    test::NiftiSpec s;
    s.dims[1] = 4, s.dims[2] = 4, s.dims[3] = 4;
    std::string voxels(64, '\0');
    for (int i = 0; i < 64; ++i)
        voxels[std::size_t(i)] = char(i % 3);
    test::writeFile(dir.file("atlas.nii"), test::niftiHeader(s) + voxels);
    test::writeFile(dir.file("atlas.nii.txt"), "1 Precentral_L\n2 Precentral_R\n");
    const std::string out = runInfo({dir.file("atlas.nii"), "--summary"});
    EXPECT_NE(out.find("atlas: 4x4x4 uint8"), std::string::npos) << out;
    EXPECT_NE(out.find("label"), std::string::npos) << out;
    EXPECT_NE(out.find("2 labels: 1 Precentral_L, 2 Precentral_R"), std::string::npos) << out;
}

TEST(InfoCommand, ScalarSummaryShowsRangeAndUnit) {
    test::TempFolder dir;
    const std::string out = runInfo({writeCt(dir), "--raw-dims", "8x6x4", "--raw-type", "int16",
                                     "--raw-endian", "big", "--unit", "HU", "--summary"});
    EXPECT_NE(out.find("head: 8x6x4 int16 big-endian"), std::string::npos) << out;
    EXPECT_NE(out.find("range -1000..1500 HU"), std::string::npos) << out;
}

// A 4-D series is described, not refused: how many volumes it holds, and the statistics of
// frame 0 or of the one --frame names.
TEST(InfoCommand, ASeriesSaysHowManyVolumesItHoldsAndDescribesOne) {
    test::TempFolder dir;
    std::string voxels;
    for (int v = 0; v < 4 * 3 * 2 * 3; ++v)
        voxels += char(v); // frame f holds 24 f .. 24 f + 23
    const std::string path = dir.file("series.nrrd");
    test::writeFile(path, "NRRD0004\ntype: uint8\ndimension: 4\nsizes: 4 3 2 3\n"
                          "kinds: domain domain domain list\nencoding: raw\n\n" + voxels);
    const auto first = nlohmann::json::parse(runInfo({path}));
    EXPECT_EQ(first["frames"], 3);
    EXPECT_EQ(first["frame"], 0);
    EXPECT_EQ(first["dims"], nlohmann::json::parse("[4, 3, 2]"));
    EXPECT_EQ(first["range"]["min"], 0);
    EXPECT_EQ(first["range"]["max"], 23);
    const auto last = nlohmann::json::parse(runInfo({path, "--frame", "2"}));
    EXPECT_EQ(last["frame"], 2);
    EXPECT_EQ(last["range"]["min"], 48);
    EXPECT_EQ(last["range"]["max"], 71);
    const std::string summary = runInfo({path, "--summary"});
    EXPECT_NE(summary.find("frame 0 of a series of 3 (--frame N for another)"), std::string::npos)
        << summary;
    EXPECT_THROW(runInfo({path, "--frame", "3"}), Error); // the frames are 0..2
    // One volume says nothing of frames.
    const auto single = nlohmann::json::parse(runInfo({writeCt(dir), "--raw-dims", "8x6x4",
                                                       "--raw-type", "int16", "--raw-endian", "big"}));
    EXPECT_FALSE(single.contains("frames"));
}

TEST(InfoCommand, DirectoriesAndBadOptionsAreErrors) {
    test::TempFolder dir;
    EXPECT_THROW(runInfo({dir.path()}), Error);
    EXPECT_THROW(runInfo({writeCt(dir), "--raw-type", "int16"}),
                 Error); // --raw-type without --raw-dims
    EXPECT_THROW(runInfo({writeCt(dir), "--bogus", "1"}), Error);
    try { // a side beyond the largest is refused before any size is multiplied
        runInfo({writeCt(dir), "--raw-dims", "8x6x4000000000000000000"});
        ADD_FAILURE() << "read";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("at most 65536 a side"), std::string::npos) << e.what();
    }
    EXPECT_THROW(runInfo({}), Error);
}

} // namespace
} // namespace svr
