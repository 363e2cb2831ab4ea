// kill -9 during `svr-preprocess build` at 20 random moments: the dataset directory always holds
// either the previous complete dataset or the new complete one (or, for a first build, none).
// A disk that fills during a build (RLIMIT_FSIZE) ends it with a clear error and the previous
// dataset untouched.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <random>
#include <thread>

#include "store/brick_store.h"

namespace svr {

namespace {

namespace fs = std::filesystem;

const std::string kTool = std::string(SVR_BINARY_DIR) + "/bin/svr-preprocess";

// fileSizeLimit > 0: the build's files may not grow past it (RLIMIT_FSIZE, SIGXFSZ ignored, so
// a write past it fails with EFBIG as on a full disk); stderr then goes to `errors`.
pid_t startBuild(const std::string& spec, const std::string& out, bool overwrite,
                 rlim_t fileSizeLimit = 0, const std::string& errors = "/dev/null") {
    pid_t pid = fork();
    if (pid == 0) {
        std::freopen("/dev/null", "w", stdout);
        std::freopen(errors.c_str(), "w", stderr);
        if (fileSizeLimit > 0) {
            signal(SIGXFSZ, SIG_IGN);
            const rlimit limit{fileSizeLimit, fileSizeLimit};
            setrlimit(RLIMIT_FSIZE, &limit);
        }
        if (overwrite)
            execl(kTool.c_str(), kTool.c_str(), "build", spec.c_str(), "-o", out.c_str(), "--quiet",
                  "--overwrite", (char*)nullptr);
        else
            execl(kTool.c_str(), kTool.c_str(), "build", spec.c_str(), "-o", out.c_str(), "--quiet",
                  (char*)nullptr);
        _exit(127);
    }
    return pid;
}

int waitExit(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

// Opens the dataset and reads every brick of every method; returns its x dimension.
std::int64_t verifyComplete(const std::string& dir) {
    auto store = BrickStore::open(dir);
    const LevelGeometry& g = store->geometry();
    for (int level = 0; level < g.levelCount; ++level)
        for (std::int64_t i = 0; i < g.brickCount(level); ++i)
            for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
                const auto& b = g.bricks[std::size_t(level)];
                store->brick({m, std::uint8_t(level), std::uint32_t(i % b[0]),
                              std::uint32_t((i / b[0]) % b[1]), std::uint32_t(i / (b[0] * b[1]))});
            }
    return store->volume().dims[0];
}

double buildSeconds(const std::string& spec, const std::string& out) {
    auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(waitExit(startBuild(spec, out, true)), 0);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

} // namespace

TEST(BuildAtomicity, KillNineAtRandomMomentsNeverLeavesAHalfDataset) {
    ASSERT_TRUE(fs::exists(kTool)) << kTool;
    fs::path root = fs::path(::testing::TempDir()) / ("svr_kill_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    const std::string dir = (root / "ds").string();
    const std::string oldSpec = "phantom:ct:64x64x64", newSpec = "phantom:ct:144x144x144";

    // How long a whole build takes here, so the kills land all through it, commit included.
    const double full = buildSeconds(newSpec, dir);
    ASSERT_EQ(verifyComplete(dir), 144);
    fs::remove_all(dir);

    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> when(0.0, full * 1.1);
    int sawOld = 0, sawNew = 0, sawNone = 0;
    for (int trial = 0; trial < 20; ++trial) {
        const bool fresh = trial % 3 == 0; // a first build, or a rebuild over an old dataset
        fs::remove_all(dir);
        if (!fresh) {
            ASSERT_EQ(waitExit(startBuild(oldSpec, dir, false)), 0);
        }
        pid_t pid = startBuild(newSpec, dir, true);
        std::this_thread::sleep_for(std::chrono::duration<double>(when(rng)));
        kill(pid, SIGKILL);
        waitExit(pid);
        if (!fs::exists(dir)) {
            ASSERT_TRUE(fresh) << "trial " << trial << ": the previous dataset was lost";
            ++sawNone;
            continue;
        }
        std::int64_t x = 0;
        ASSERT_NO_THROW(x = verifyComplete(dir)) << "trial " << trial;
        ASSERT_TRUE(x == 144 || (!fresh && x == 64)) << "trial " << trial << ": dims " << x;
        (x == 144 ? sawNew : sawOld)++;
    }
    // Leftover temporary folders are cleaned up by the next build of the same dataset.
    ASSERT_EQ(waitExit(startBuild(oldSpec, dir, true)), 0);
    int leftovers = 0;
    for (auto& e : fs::directory_iterator(root)) leftovers += e.path().filename() != "ds";
    EXPECT_EQ(leftovers, 0);
    std::printf("kills: %d left the new dataset, %d the old one, %d none (first builds)\n", sawNew,
                sawOld, sawNone);
    fs::remove_all(root);
}

TEST(BuildAtomicity, ADiskThatFillsEndsTheBuildWithAnErrorAndKeepsThePreviousDataset) {
    ASSERT_TRUE(fs::exists(kTool)) << kTool;
    fs::path root = fs::path(::testing::TempDir()) / ("svr_full_" + std::to_string(getpid()));
    fs::remove_all(root);
    fs::create_directories(root);
    const std::string dir = (root / "ds").string(), errors = (root / "stderr.txt").string();
    ASSERT_EQ(waitExit(startBuild("phantom:ct:64x64x64", dir, false)), 0);
    // The new dataset needs megabytes; the "disk" holds 256 KB of it.
    const int code = waitExit(startBuild("phantom:ct:144x144x144", dir, true, 256 << 10, errors));
    EXPECT_EQ(code, 1);
    std::string message;
    {
        std::FILE* f = std::fopen(errors.c_str(), "r");
        ASSERT_NE(f, nullptr);
        char line[512];
        while (std::fgets(line, sizeof line, f)) message += line;
        std::fclose(f);
    }
    EXPECT_NE(message.find("svr-preprocess build: error:"), std::string::npos) << message;
    EXPECT_EQ(message.find("internal error"), std::string::npos) << message;
    // The previous dataset is whole, and nothing of the failed build is left beside it.
    EXPECT_EQ(verifyComplete(dir), 64);
    int leftovers = 0;
    for (auto& e : fs::directory_iterator(root))
        leftovers += e.path().filename() != "ds" && e.path().filename() != "stderr.txt";
    EXPECT_EQ(leftovers, 0);
    std::printf("disk full: %s", message.c_str());
    fs::remove_all(root);
}

} // namespace svr
