// The svr-client binary against the real svr-server on loopback: a headless replay's frames and
// stats, its exit codes (2 for bad options and path files, 1 for an unreachable or silent
// server, each within a bounded time), and the window under Xvfb with --screenshot matching
// the final frame the stream sends.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <boost/asio/ip/tcp.hpp>
#include <nlohmann/json.hpp>

#include "client/core/camera_path.h"
#include "client/viewer/status_line.h"
#include "image/image.h"
#include "server_fixture.h"

namespace svr::client {
namespace {

using namespace std::chrono_literals;
using nlohmann::json;
using svr::test::Process;
using svr::test::readText;
using svr::test::ServerProcess;
using svr::test::TempDir;
using svr::test::writeText;

const std::string kClient = SVR_BINARY_DIR "/bin/svr-client";

struct ClientRun {
    int code = -1;
    std::string err;
    std::chrono::milliseconds took{0};
};

// Runs svr-client with `args`; its exit code (-1: still running after `limit`, then killed).
ClientRun client(const std::vector<std::string>& args, std::chrono::milliseconds limit = 60s) {
    TempDir logs("client-log");
    std::vector<std::string> all{kClient};
    all.insert(all.end(), args.begin(), args.end());
    const auto start = std::chrono::steady_clock::now();
    Process p(all, {}, logs.file("stderr.txt"));
    ClientRun r;
    r.code = p.waitExit(limit);
    r.took = std::chrono::duration_cast<std::chrono::milliseconds>(
        std::chrono::steady_clock::now() - start);
    r.err = p.stderrText();
    return r;
}

std::string url(unsigned short port) {
    return "ws://127.0.0.1:" + std::to_string(port);
}

// A ~2 s path over the server's "ct": two bursts of orbiting, each followed by stillness.
std::string writeOrbitPath(unsigned short port, const TempDir& dir) {
    const auto response = svr::test::httpGet(port, "/api/v1/datasets/ct");
    const DatasetFrame frame = datasetFrameFromDescription(json::parse(response.body()), "ct");
    OrbitOptions o;
    o.bursts = 2;
    o.stepsPerBurst = 20;
    o.stepMs = 25;
    o.degreesPerBurst = 40;
    o.stillMs = 500;
    const std::string path = dir.file("orbit.json");
    writeText(path, cameraPathToJson(orbitPath(frame, o)).dump());
    return path;
}

TEST(ClientProcess, AHeadlessReplayWritesFramesAndStats) {
    ServerProcess server;
    TempDir dir("client-replay");
    const std::string path = writeOrbitPath(server.port(), dir);
    ::unsetenv("DISPLAY"); // headless needs no display
    const ClientRun r = client({url(server.port()), "--dataset", "ct", "--headless", "--path", path,
                                "--out", dir.file("out"), "--size", "96x64", "--timeout", "30"});
    ASSERT_EQ(r.code, 0) << r.err << server.log();
    const json stats = json::parse(readText(dir.file("out/stats.json")));
    const json& frames = stats["frames"];
    EXPECT_GT(frames["total"].get<int>(), 0);
    EXPECT_GT(frames["interactive"].get<int>(), 0);
    EXPECT_GE(frames["final"].get<int>(), 1);
    EXPECT_EQ(frames["total"].get<int>(), frames["interactive"].get<int>() +
                                              frames["refine"].get<int>() +
                                              frames["final"].get<int>());
    const json& latency = stats["latencyMs"];
    EXPECT_GT(latency["count"].get<int>(), 0);
    EXPECT_GT(latency["p50"].get<double>(), 0);
    EXPECT_LE(latency["p50"].get<double>(), latency["p95"].get<double>());
    EXPECT_LE(latency["p95"].get<double>(), latency["p99"].get<double>());
    EXPECT_LT(latency["p99"].get<double>(), 30000);
    EXPECT_GT(stats["fps"].get<double>(), 0);
    EXPECT_GT(stats["bytesPerSecond"].get<double>(), 0);
    EXPECT_EQ(stats["errors"]["count"], 0);
    EXPECT_TRUE(stats["lastInputFinal"].get<bool>());
    // The last still period (after the path's last view) has its time to final.
    ASSERT_FALSE(stats["stillPeriods"].empty());
    const json& last = stats["stillPeriods"].back();
    const json steps = json::parse(readText(path));
    int lastView = -1;
    for (std::size_t i = 0; i < steps.size(); ++i)
        if (steps[i].contains("view")) lastView = int(i);
    EXPECT_EQ(last["step"].get<int>(), lastView) << last;
    EXPECT_GT(last["timeToFinalMs"].get<double>(), 0);
    EXPECT_EQ(stats["lastTimeToFinalMs"], last["timeToFinalMs"]);
    // Every frame is on disk; the final one is a JPEG of the requested size.
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.file("out")))
        files += entry.path().filename().string().rfind("frame-", 0) == 0;
    EXPECT_EQ(files, frames["total"].get<int>());
    const std::string finalJpeg = readText(dir.file("out/" + last["frame"].get<std::string>()));
    const Image8 image = decodeJpeg(reinterpret_cast<const std::uint8_t*>(finalJpeg.data()),
                                    finalJpeg.size(), "final");
    EXPECT_EQ(image.width, 96);
    EXPECT_EQ(image.height, 64);
}

TEST(ClientProcess, BadOptionsExit2WithOneLine) {
    for (const std::vector<std::string>& args :
         {std::vector<std::string>{},
          {"ws://127.0.0.1:1"},
          {"http://127.0.0.1:1", "--dataset", "ct"},
          {"ws://127.0.0.1:1", "--dataset", "ct", "--size", "big"},
          {"ws://127.0.0.1:1", "--dataset", "ct", "--headless", "--path", "p.json"}}) {
        const ClientRun r = client(args, 10s);
        EXPECT_EQ(r.code, 2) << r.err;
        EXPECT_EQ(r.err.rfind("svr-client: ", 0), 0u) << r.err;
        EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    }
}

TEST(ClientProcess, ABadPathFileExits2NamingTheStep) {
    TempDir dir("client-badpath");
    writeText(dir.file("bad.json"), R"([{"timeMs": 0, "view": {"camera": {"position": [0, 0, 10]}}},
        {"timeMs": 10, "view": {"camera": {"viewUp": [0, 0, 0]}}}])");
    ClientRun r = client({"ws://127.0.0.1:1", "--dataset", "ct", "--headless", "--path",
                          dir.file("bad.json"), "--out", dir.file("out")},
                         10s);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("step 1"), std::string::npos) << r.err;
    r = client({"ws://127.0.0.1:1", "--dataset", "ct", "--headless", "--path",
                dir.file("missing.json"), "--out", dir.file("out")},
               10s);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("missing.json"), std::string::npos) << r.err;
}

TEST(ClientProcess, AnUnreachableServerExits1Soon) {
    TempDir dir("client-unreachable");
    writeText(dir.file("p.json"), R"([{"timeMs": 0}])");
    unsigned short closed;
    {
        boost::asio::io_context ioc;
        boost::asio::ip::tcp::acceptor a(ioc, {boost::asio::ip::make_address("127.0.0.1"), 0});
        closed = a.local_endpoint().port();
    }
    ClientRun r = client({url(closed), "--dataset", "ct", "--headless", "--path",
                          dir.file("p.json"), "--out", dir.file("out"), "--timeout", "5"},
                         20s);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("cannot connect to 127.0.0.1:" + std::to_string(closed)),
              std::string::npos)
        << r.err;
    EXPECT_LT(r.took, 5s);
    // A port that takes the connection and then says nothing: bounded by --timeout.
    boost::asio::io_context ioc;
    boost::asio::ip::tcp::acceptor silent(ioc, {boost::asio::ip::make_address("127.0.0.1"), 0});
    r = client({url(silent.local_endpoint().port()), "--dataset", "ct", "--headless", "--path",
                dir.file("p.json"), "--out", dir.file("out"), "--timeout", "2"},
               20s);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("svr-client: "), std::string::npos) << r.err;
    EXPECT_LT(r.took, 6s);
}

TEST(ClientProcess, AWrongDatasetExits1SayingWhy) {
    ServerProcess server;
    TempDir dir("client-nodataset");
    writeText(dir.file("p.json"), R"([{"timeMs": 0}])");
    const ClientRun r = client({url(server.port()), "--dataset", "nosuch", "--headless", "--path",
                                dir.file("p.json"), "--out", dir.file("out"), "--timeout", "10"},
                               20s);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("1008"), std::string::npos) << r.err;
}

TEST(ClientProcess, WithoutADisplayTheWindowExits1SayingWhatToDo) {
    ::unsetenv("DISPLAY");
    ::unsetenv("WAYLAND_DISPLAY");
    ::unsetenv("SDL_VIDEODRIVER");
    ClientRun r = client({"ws://127.0.0.1:1", "--dataset", "ct"}, 20s);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("use --headless"), std::string::npos) << r.err;
    ::setenv("DISPLAY", ":32123", 1); // nothing answers there: SDL would fall back to offscreen
    r = client({"ws://127.0.0.1:1", "--dataset", "ct"}, 20s);
    EXPECT_EQ(r.code, 1) << r.err;
    EXPECT_NE(r.err.find("use --headless"), std::string::npos) << r.err;
}

// Xvfb on a free display (-displayfd), stopped with SIGTERM at the end.
class VirtualDisplay {
public:
    explicit VirtualDisplay(const TempDir& dir)
        : mProcess({"/usr/bin/Xvfb", "-displayfd", "1", "-screen", "0", "640x480x24", "-nolisten",
                    "tcp"},
                   {}, dir.file("xvfb.txt")) {
        mDisplay = mProcess.readLine(20s);
    }
    ~VirtualDisplay() {
        ::kill(mProcess.pid(), SIGTERM);
        mProcess.waitExit(5s);
    }
    std::string display() const { return mDisplay.empty() ? "" : ":" + mDisplay; }
    std::string log() const { return mProcess.stderrText(); }

private:
    Process mProcess;
    std::string mDisplay;
};

TEST(ClientProcess, TheWindowShowsTheFinalFrameUnderXvfb) {
    if (!std::filesystem::exists("/usr/bin/Xvfb"))
        GTEST_SKIP() << "Xvfb is not installed (bash scripts/install-deps.sh test installs it)";
    ServerProcess server;
    TempDir dir("client-window");
    // The stream's final frame of the default view at the window's size, as a headless replay
    // writes it: what the window must show.
    writeText(dir.file("still.json"), R"([{"timeMs": 0}])");
    const int width = 240, height = 180;
    const std::string size = std::to_string(width) + "x" + std::to_string(height);
    ClientRun r = client({url(server.port()), "--dataset", "ct", "--headless", "--path",
                          dir.file("still.json"), "--out", dir.file("still"), "--size", size});
    ASSERT_EQ(r.code, 0) << r.err;
    const json stats = json::parse(readText(dir.file("still/stats.json")));
    const std::string jpeg =
        readText(dir.file("still/" + stats["stillPeriods"].back()["frame"].get<std::string>()));
    const Image8 expected =
        decodeJpeg(reinterpret_cast<const std::uint8_t*>(jpeg.data()), jpeg.size(), "final");

    VirtualDisplay x(dir);
    ASSERT_FALSE(x.display().empty()) << "Xvfb did not start: " << x.log();
    ::setenv("DISPLAY", x.display().c_str(), 1);
    r = client({url(server.port()), "--dataset", "ct", "--size", size, "--screenshot",
                dir.file("shot.png"), "--exit-after-screenshot", "--timeout", "30"});
    ASSERT_EQ(r.code, 0) << r.err << x.log();
    const Image8 shot = readPng(dir.file("shot.png"));
    ASSERT_EQ(shot.width, width);
    ASSERT_EQ(shot.height, height);
    // Not uniform, and the picture above the status bar is the final frame (1:1, no scaling).
    const int bar = StatusLine::barHeight(1);
    double sum = 0, sumSq = 0, diff = 0;
    int lit = 0;
    const int rows = height - bar, n = rows * width;
    for (int y = 0; y < rows; ++y)
        for (int x0 = 0; x0 < width; ++x0)
            for (int c = 0; c < 3; ++c) {
                const std::size_t i =
                    (std::size_t(y) * std::size_t(width) + std::size_t(x0)) * 4 + std::size_t(c);
                const double v = shot.rgba[i];
                sum += v;
                sumSq += v * v;
                diff += std::abs(v - double(expected.rgba[i]));
                lit += c == 0 && shot.rgba[i] + shot.rgba[i + 1] + shot.rgba[i + 2] > 60;
            }
    const double mean = sum / (3.0 * n);
    EXPECT_GT(std::sqrt(sumSq / (3.0 * n) - mean * mean), 10) << "a uniform screenshot";
    EXPECT_GT(lit, n / 20) << "the volume covers some of the window";
    EXPECT_LT(diff / (3.0 * n), 2.0) << "the window shows the final frame";
    // The status bar is drawn over the bottom and says FINAL (its pixels differ from the frame's).
    double barDiff = 0;
    for (int y = rows; y < height; ++y)
        for (int x0 = 0; x0 < width; ++x0) {
            const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x0)) * 4;
            barDiff += std::abs(double(shot.rgba[i]) - double(expected.rgba[i]));
        }
    EXPECT_GT(barDiff, 0.0);
}

} // namespace
} // namespace svr::client
