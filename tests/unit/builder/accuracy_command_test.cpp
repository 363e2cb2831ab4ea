// `svr-preprocess info DATASET --accuracy --source FILE` on a signed 16-bit label volume whose
// file does not say it holds labels (built with --kind label): the source is read as the
// dataset was built from it, so the figures describe the octree, not a 32768 offset; a source
// given with a different kind is refused with an error that says what to type.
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

} // namespace

} // namespace svr
