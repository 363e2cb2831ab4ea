// svr-render and the patient's orientation: the same voxels in a right-handed (LPS) and a
// left-handed (LAS, rows running to the front) frame. The anterior view, the default, shows the
// patient's left on the picture's right in both (the left-handed frame's picture written
// flipped, as the viewers show it); --view-preset left looks at that side; a bad name is refused.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include "image/image.h"
#include "server_fixture.h"

namespace svr::test {
namespace {

const std::string kPreprocessBinary = SVR_BINARY_DIR "/bin/svr-preprocess";
constexpr int kSide = 16;

// A 16^3 uint8 volume, 0 but for a block of 200 at the patient's left (x 11..14: +x is left
// in both frames), y and z in the middle.
void writeVolume(const std::string& dir, const std::string& name, const std::string& directions) {
    std::vector<char> voxels(std::size_t(kSide * kSide * kSide), 0);
    for (int z = 5; z < 11; ++z)
        for (int y = 5; y < 11; ++y)
            for (int x = 11; x < 15; ++x) voxels[std::size_t((z * kSide + y) * kSide + x)] = char(200);
    std::ofstream(dir + "/" + name + ".raw", std::ios::binary).write(voxels.data(), std::streamsize(voxels.size()));
    writeText(dir + "/" + name + ".nhdr",
              "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 16 16 16\nspace: left-posterior-superior\n"
              "space directions: " + directions + "\nencoding: raw\ndata file: " + name + ".raw\n");
}

int run(const TempDir& work, const std::vector<std::string>& args) {
    Process p(args, {}, work.file("stderr.txt"));
    return p.waitExit(60s);
}

// The mean x of the pixels that show something, as a fraction of the width.
double coverageCentreX(const Image8& image) {
    double sum = 0, count = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            const std::uint8_t* p = &image.rgba[std::size_t((y * image.width + x) * 4)];
            if (p[0] + p[1] + p[2] > 30) {
                sum += x + 0.5;
                count += 1;
            }
        }
    return count > 0 ? sum / count / image.width : -1.0;
}

TEST(RenderTool, AnteriorViewShowsThePatientsLeftOnTheRightInEitherHandedness) {
    TempDir work("render-tool");
    writeVolume(work.path(), "lps", "(1,0,0) (0,1,0) (0,0,1)");
    writeVolume(work.path(), "las", "(1,0,0) (0,-1,0) (0,0,1)");
    // An opaque block on a transparent background, whatever the histogram says.
    writeText(work.file("tf.json"), R"({"transferFunction": {"points": [[0, 0, 0, 0, 0], [100, 1, 1, 1, 0], [200, 1, 1, 1, 1]]}})");
    for (const char* name : {"lps", "las"}) {
        ASSERT_EQ(run(work, {kPreprocessBinary, "build", work.file(std::string(name) + ".nhdr"), "-o",
                             work.file(std::string(name) + "-ds"), "--quiet"}),
                  0)
            << readText(work.file("stderr.txt"));
        for (const char* preset : {"", "anterior", "posterior"}) {
            std::vector<std::string> args{kRenderBinary, work.file(std::string(name) + "-ds"), "--view",
                                          work.file("tf.json"), "-o", work.file("out.png"),
                                          "--size", "64x64", "--tolerance", "0"};
            if (*preset) {
                args.push_back("--view-preset");
                args.push_back(preset);
            }
            ASSERT_EQ(run(work, args), 0) << readText(work.file("stderr.txt"));
            const double x = coverageCentreX(readPng(work.file("out.png")));
            ASSERT_GE(x, 0.0) << name << " " << preset << ": nothing drawn";
            // Seen from the front the patient's left is on the right; from behind, on the left.
            if (std::string(preset) == "posterior")
                EXPECT_LT(x, 0.45) << name << " posterior";
            else
                EXPECT_GT(x, 0.55) << name << " " << (*preset ? preset : "default");
        }
    }
}

TEST(RenderTool, AnUnknownViewPresetIsRefusedWithTheNames) {
    TempDir work("render-tool-bad");
    writeVolume(work.path(), "lps", "(1,0,0) (0,1,0) (0,0,1)");
    ASSERT_EQ(run(work, {kPreprocessBinary, "build", work.file("lps.nhdr"), "-o", work.file("ds"), "--quiet"}), 0);
    EXPECT_NE(run(work, {kRenderBinary, work.file("ds"), "-o", work.file("out.png"), "--view-preset", "front"}), 0);
    const std::string err = readText(work.file("stderr.txt"));
    EXPECT_NE(err.find("anterior, posterior, left, right, superior, inferior"), std::string::npos) << err;
    EXPECT_FALSE(std::filesystem::exists(work.file("out.png")));
}

// The extension picks the format: .jpg is a JPEG of the same picture as the .png (within what
// JPEG loses at quality 95); any other extension, and --quality for a PNG, are refused and no
// file is written.
TEST(RenderTool, OutputFormatFollowsTheExtension) {
    TempDir work("render-tool-format");
    writeVolume(work.path(), "lps", "(1,0,0) (0,1,0) (0,0,1)");
    ASSERT_EQ(run(work, {kPreprocessBinary, "build", work.file("lps.nhdr"), "-o", work.file("ds"), "--quiet"}), 0);
    const std::vector<std::string> common{kRenderBinary, work.file("ds"), "--size", "48x40", "--tolerance", "0"};
    auto with = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = common;
        args.insert(args.end(), extra.begin(), extra.end());
        return args;
    };
    ASSERT_EQ(run(work, with({"-o", work.file("out.png")})), 0) << readText(work.file("stderr.txt"));
    ASSERT_EQ(run(work, with({"-o", work.file("out.JPG"), "--quality", "95"})), 0) << readText(work.file("stderr.txt"));
    const Image8 png = readPng(work.file("out.png"));
    const std::string jpegBytes = readText(work.file("out.JPG"));
    const Image8 jpeg = decodeJpeg(reinterpret_cast<const std::uint8_t*>(jpegBytes.data()), jpegBytes.size(), "out.JPG");
    ASSERT_EQ(jpeg.width, 48);
    ASSERT_EQ(jpeg.height, 40);
    double error = 0, lit = 0;
    for (std::size_t i = 0; i < png.rgba.size(); i += 4)
        for (int c = 0; c < 3; ++c) {
            error += std::abs(int(png.rgba[i + c]) - int(jpeg.rgba[i + c]));
            lit += png.rgba[i + c];
        }
    EXPECT_GT(lit, 0.0) << "the PNG shows nothing";
    EXPECT_LT(error / double(png.rgba.size() / 4 * 3), 6.0) << "mean error per channel, of 255";

    for (const std::vector<std::string>& bad :
         {std::vector<std::string>{"-o", work.file("out.bmp")},
          std::vector<std::string>{"-o", work.file("q.png"), "--quality", "80"},
          std::vector<std::string>{"-o", work.file("q.jpg"), "--quality", "0"},
          std::vector<std::string>{"-o", work.file("e.png"), "--split-edge", "5"}}) {
        EXPECT_NE(run(work, with(bad)), 0) << bad[1];
        EXPECT_FALSE(std::filesystem::exists(bad[1])) << bad[1];
        EXPECT_FALSE(readText(work.file("stderr.txt")).empty()) << bad[1];
    }
    EXPECT_NE(readText(work.file("stderr.txt")).find("--split-edge"), std::string::npos);
}

} // namespace
} // namespace svr::test
