// `svr-preprocess info DATASET --accuracy --source FILE` on a signed 16-bit label volume whose
// file does not say it holds labels (built with --kind label): the source is read as the
// dataset was built from it, so the figures describe the octree, not a 32768 offset; a source
// given with a different kind is refused with an error that says what to type. Likewise the
// volume of a series a dataset was built from.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

namespace svr {

namespace {

namespace fs = std::filesystem;

const std::string kTool = std::string(SVR_BINARY_DIR) + "/bin/svr-preprocess";

// Runs the tool; returns its exit code, stdout and stderr.
int run(const std::vector<std::string>& args, std::string* out, std::string* err) {
    const fs::path dir = fs::path(::testing::TempDir());
    const std::string o = (dir / ("acc_out_" + std::to_string(getpid()))).string();
    const std::string e = (dir / ("acc_err_" + std::to_string(getpid()))).string();
    pid_t pid = fork();
    if (pid == 0) {
        std::freopen(o.c_str(), "w", stdout);
        std::freopen(e.c_str(), "w", stderr);
        std::vector<char*> argv{const_cast<char*>(kTool.c_str())};
        for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
        argv.push_back(nullptr);
        execv(kTool.c_str(), argv.data());
        _exit(127);
    }
    int status = 0;
    waitpid(pid, &status, 0);
    auto slurp = [](const std::string& path) {
        std::ifstream in(path);
        return std::string(std::istreambuf_iterator<char>(in), {});
    };
    *out = slurp(o);
    *err = slurp(e);
    fs::remove(o);
    fs::remove(e);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(AccuracyCommand, SignedLabelFileBuiltAsLabelsMeasuresTheOctree) {
    ASSERT_TRUE(fs::exists(kTool)) << kTool;
    const fs::path root = fs::path(::testing::TempDir()) / ("svr_acc16_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    // Labels 0..3 as little-endian int16: two balls and a slab, a header that names no kind.
    const int n = 64; // two levels of 32^3 bricks
    const std::string file = (root / "labels16.nrrd").string();
    {
        std::ofstream f(file, std::ios::binary);
        f << "NRRD0004\ntype: int16\ndimension: 3\nsizes: " << n << " " << n << " " << n
          << "\nspacings: 1 1 1\nencoding: raw\nendian: little\n\n";
        for (int k = 0; k < n; ++k)
            for (int j = 0; j < n; ++j)
                for (int i = 0; i < n; ++i) {
                    auto inBall = [&](double cx, double cy, double cz, double r) {
                        return std::hypot(i + 0.5 - cx, j + 0.5 - cy, k + 0.5 - cz) < r;
                    };
                    std::int16_t v = inBall(20, 24, 28, 14) ? 1 : inBall(44, 40, 36, 12) ? 2
                                     : (k > 52 ? 3 : 0);
                    f.put(char(v & 0xff)).put(char((v >> 8) & 0xff));
                }
    }
    const std::string dataset = (root / "ds").string();
    std::string out, err;
    ASSERT_EQ(run({"build", file, "-o", dataset, "--kind", "label", "--quiet"}, &out, &err), 0) << err;
    ASSERT_EQ(run({"info", dataset, "--accuracy", "--source", file, "--quiet"}, &out, &err), 0) << err;
    const nlohmann::json j = nlohmann::json::parse(out);
    int rows = 0;
    for (const auto& r : j.at("accuracy")) {
        ++rows;
        // A 32768 offset reads as 100 % misclassified and an RMSE near 32768.
        EXPECT_LT(r.at("misclassified").get<double>(), 0.25) << r.dump();
        EXPECT_LT(r.at("rmse").get<double>(), 3.0) << r.dump();
        if (r.at("method") == "split") {
            EXPECT_LT(r.at("misclassified").get<double>(), 0.05) << r.dump();
        }
    }
    EXPECT_EQ(rows, 3); // one coarse level, three methods
    // Told to read the source as a scalar volume, the command refuses and says what to give.
    EXPECT_EQ(run({"info", dataset, "--accuracy", "--source", file, "--kind", "scalar", "--quiet"},
                  &out, &err),
              1);
    EXPECT_NE(err.find("give --kind label"), std::string::npos) << err;
    fs::remove_all(root);
}

// A dataset built from one volume of a series records it (build.frame), and --accuracy reads that
// volume again without being told; another frame, named, measures as far worse.
TEST(AccuracyCommand, ADatasetOfASeriesFrameIsMeasuredAgainstThatFrame) {
    ASSERT_TRUE(fs::exists(kTool)) << kTool;
    const fs::path root = fs::path(::testing::TempDir()) / ("svr_accseries_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    const int n = 64;
    const std::string file = (root / "series.nrrd").string();
    {
        std::ofstream f(file, std::ios::binary);
        f << "NRRD0004\ntype: uint8\ndimension: 4\nsizes: " << n << " " << n << " " << n
          << " 2\nkinds: domain domain domain time\nencoding: raw\n\n";
        for (int frame = 0; frame < 2; ++frame) // a ball that moves between the frames
            for (int k = 0; k < n; ++k)
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        const double c = frame == 0 ? 20 : 44;
                        f.put(char(std::hypot(i + 0.5 - c, j + 0.5 - 32, k + 0.5 - 32) < 14 ? 200 : 10));
                    }
    }
    const std::string dataset = (root / "ds").string();
    std::string out, err;
    EXPECT_EQ(run({"build", file, "-o", dataset, "--quiet"}, &out, &err), 1);
    EXPECT_NE(err.find("pick one with --frame N (0..1)"), std::string::npos) << err;
    ASSERT_EQ(run({"build", file, "-o", dataset, "--frame", "1", "--quiet"}, &out, &err), 0) << err;
    auto nearestRmse = [&](std::vector<std::string> extra) {
        std::vector<std::string> args = {"info", dataset, "--accuracy", "--quiet"};
        args.insert(args.end(), extra.begin(), extra.end());
        EXPECT_EQ(run(args, &out, &err), 0) << err;
        const nlohmann::json j = nlohmann::json::parse(out);
        for (const auto& r : j.at("accuracy"))
            if (r.at("method") == "nearest") return r.at("rmse").get<double>();
        ADD_FAILURE() << out;
        return -1.0;
    };
    const double own = nearestRmse({}), other = nearestRmse({"--frame", "0"});
    EXPECT_LT(own * 4, other) << own << " " << other;
    // A phantom has no frames: the option is refused, not ignored.
    EXPECT_EQ(run({"build", "phantom:ct:16x16x16", "-o", (root / "p").string(), "--frame", "1",
                   "--quiet"},
                  &out, &err),
              1);
    EXPECT_NE(err.find("--frame applies to volume files, not to a phantom"), std::string::npos)
        << err;
    fs::remove_all(root);
}

} // namespace

} // namespace svr
