// svr-loadtest end to end: the real svr-server on a loopback port over small phantoms, the
// real svr-loadtest for a few seconds; its report's structure and sanity, its chart, the HTTP
// mode, the sweep, make-path, Ctrl-C, and the options it refuses (exit 2, one line).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "client/core/camera_path.h"
#include "image/image.h"
#include "server_fixture.h"

namespace svr::test {
namespace {

using nlohmann::json;

const std::string kLoadtest = SVR_BINARY_DIR "/bin/svr-loadtest";

struct Outcome {
    int code = -1;
    std::string out, err;
};

// Runs svr-loadtest with `args` to its end (at most `limit`), or sends SIGINT after
// `interruptAfter`.
Outcome loadtest(std::vector<std::string> args, std::chrono::milliseconds limit = 60s,
                 std::chrono::milliseconds interruptAfter = 0ms, const std::string& token = "") {
    TempDir logs("loadtest-log");
    args.insert(args.begin(), kLoadtest);
    Process p(args, {"SVR_TOKEN=" + token}, logs.file("stderr.txt"));
    Outcome o;
    if (interruptAfter.count() > 0) {
        std::this_thread::sleep_for(interruptAfter);
        ::kill(p.pid(), SIGINT);
    }
    o.code = p.waitExit(limit);
    // readLine gives "" for an empty line and at the end: two in a row end the output.
    for (int empties = 0; empties < 2;) {
        const std::string line = p.readLine(100ms);
        empties = line.empty() ? empties + 1 : 0;
        o.out += line + "\n";
    }
    o.err = p.stderrText();
    return o;
}

json readJson(const std::string& path) {
    json j = json::parse(readText(path), nullptr, false);
    EXPECT_FALSE(j.is_discarded()) << path;
    return j;
}

void expectOrderedLatency(const json& l, const std::string& where) {
    EXPECT_GT(l["count"].get<int>(), 0) << where;
    EXPECT_GT(l["p50"].get<double>(), 0) << where;
    EXPECT_LE(l["p50"].get<double>(), l["p95"].get<double>()) << where;
    EXPECT_LE(l["p95"].get<double>(), l["p99"].get<double>()) << where;
    EXPECT_LE(l["p99"].get<double>(), l["max"].get<double>()) << where;
}

std::string url(const ServerProcess& s) {
    return "ws://127.0.0.1:" + std::to_string(s.port());
}

TEST(Loadtest, TwoSessionsReportFramesLatencyAndFinals) {
    ServerProcess server;
    TempDir dir("loadtest");
    const Outcome o = loadtest({url(server), "--dataset", "ct", "--sessions", "2", "--duration",
                                "3", "--size", "96x64", "--stagger", "150", "--decode",
                                "--chart-size", "640x480", "--out", dir.file("r.json")});
    ASSERT_EQ(o.code, 0) << o.err << o.out;
    EXPECT_NE(o.out.find("overall"), std::string::npos) << o.out;
    const json r = readJson(dir.file("r.json"));
    EXPECT_EQ(r["mode"], "stream");
    EXPECT_EQ(r["config"]["sessions"], 2);
    EXPECT_EQ(r["config"]["size"], "96x64");
    const json& all = r["overall"];
    EXPECT_GT(all["frames"]["total"].get<double>(), 0);
    EXPECT_EQ(all["sessionsCompleted"], 2) << all["errors"].dump();
    EXPECT_EQ(all["errors"]["count"], 0) << all["errors"].dump();
    expectOrderedLatency(all["latencyMs"], "overall");
    ASSERT_EQ(r["sessions"].size(), 2u);
    for (const auto& s : r["sessions"]) {
        const std::string where = "session " + s["index"].dump();
        EXPECT_GE(s["frames"]["final"].get<double>(), 1) << where;
        EXPECT_GE(s["timeToFinalMs"]["count"].get<int>(), 1) << where;
        EXPECT_GT(s["timeToFinalMs"]["p50"].get<double>(), 0) << where;
        EXPECT_GT(s["fpsInteractive"].get<double>(), 0) << where;
        EXPECT_GT(s["bytesPerSecond"].get<double>(), 0) << where;
        EXPECT_GT(s["warmupMs"].get<double>(), 0) << where;
        EXPECT_GE(s["inputsSuperseded"].get<double>(), 0) << where;
        EXPECT_GT(s["client"]["decodeMs"]["count"].get<int>(), 0) << where; // --decode
        expectOrderedLatency(s["latencyMs"], where);
    }
    EXPECT_GT(r["profile"]["renderMsP50"].get<double>(), 0);
    const Image8 chart = readPng(dir.file("r.png"));
    EXPECT_EQ(chart.width, 640);
    EXPECT_EQ(chart.height, 480);
    EXPECT_EQ(r["config"]["chart"]["file"], dir.file("r.png"));
}

TEST(Loadtest, HttpModeReportsRequestsAndStatuses) {
    ServerProcess server;
    TempDir dir("loadtest-http");
    const Outcome o = loadtest({"http://127.0.0.1:" + std::to_string(server.port()), "--http",
                                "--dataset", "ct", "--sessions", "2", "--duration", "1.5", "--size",
                                "64x48", "--format", "png", "--out", dir.file("h.json")});
    ASSERT_EQ(o.code, 0) << o.err << o.out;
    const json r = readJson(dir.file("h.json"));
    EXPECT_EQ(r["mode"], "http");
    const json& all = r["overall"];
    EXPECT_GT(all["requestsOk"].get<double>(), 0);
    EXPECT_GT(all["requestsPerSecond"].get<double>(), 0);
    EXPECT_GT(all["statusCounts"]["200"].get<int>(), 0);
    // 429s from the server's rate limit are counted apart and waited out, not errors.
    EXPECT_GE(all["rateLimited"].get<int>(), 0);
    EXPECT_EQ(all["errors"]["count"], 0) << all["errors"].dump();
    expectOrderedLatency(all["latencyMs"], "http");
    EXPECT_EQ(r["clients"].size(), 2u);
}

TEST(Loadtest, SweepWritesEveryRunAndOneChart) {
    ServerProcess server;
    TempDir dir("loadtest-sweep");
    const Outcome o =
        loadtest({url(server), "--sweep", "1,2", "--dataset", "labels", "--duration", "2", "--size",
                  "64x64", "--chart-size", "800x400", "--capacity-fps", "0.01", "--capacity-p99",
                  "60000", "--out", dir.file("s.json")});
    ASSERT_EQ(o.code, 0) << o.err << o.out;
    const json r = readJson(dir.file("s.json"));
    EXPECT_EQ(r["mode"], "sweep");
    ASSERT_EQ(r["runs"].size(), 2u);
    for (int i = 0; i < 2; ++i) {
        const json& run = r["runs"][std::size_t(i)]["overall"];
        EXPECT_EQ(run["sessions"], i + 1);
        EXPECT_GT(run["frames"]["total"].get<double>(), 0);
        expectOrderedLatency(run["latencyMs"], "sweep run " + std::to_string(i));
    }
    const Image8 chart = readPng(dir.file("s.png"));
    EXPECT_EQ(chart.width, 800);
    EXPECT_EQ(chart.height, 400);
    // The capacity under the bar given, reported in the JSON and the table (its rule is
    // LoadtestCapacity's, on made-up runs).
    const json& capacity = r["capacity"];
    EXPECT_EQ(capacity["fps"], 0.01);
    EXPECT_EQ(capacity["p99Ms"], 60000.0);
    const int held = capacity["sessions"].get<int>();
    EXPECT_TRUE(held == 0 || held == 1 || held == 2) << held;
    EXPECT_EQ(capacity["atLimit"].get<bool>(), held == 2);
    EXPECT_NE(o.out.find("capacity: " + std::to_string(held)), std::string::npos) << o.out;

    // A bar no run holds (1000 interactive fps each): no capacity.
    const Outcome high =
        loadtest({url(server), "--sweep", "1", "--dataset", "labels", "--duration", "1", "--size",
                  "64x64", "--capacity-fps", "1000", "--out", dir.file("h.json")});
    ASSERT_EQ(high.code, 0) << high.err << high.out;
    const json h = readJson(dir.file("h.json"));
    EXPECT_EQ(h["capacity"]["sessions"], 0);
    EXPECT_FALSE(h["capacity"]["atLimit"].get<bool>());
    EXPECT_EQ(h["capacity"]["fps"], 1000.0);
    EXPECT_EQ(h["capacity"]["p99Ms"], 33.0) << "the default p99 bar";
}

TEST(Loadtest, CtrlCStopsEarlyAndStillReports) {
    ServerProcess server;
    TempDir dir("loadtest-int");
    const auto start = std::chrono::steady_clock::now();
    const Outcome o = loadtest({url(server), "--dataset", "ct", "--sessions", "2", "--duration",
                                "60", "--size", "64x48", "--out", dir.file("i.json")},
                               30s, 2500ms);
    EXPECT_EQ(o.code, 0) << o.err;
    EXPECT_LT(std::chrono::steady_clock::now() - start, 15s);
    const json r = readJson(dir.file("i.json"));
    EXPECT_TRUE(r["config"]["interrupted"].get<bool>());
    EXPECT_GT(r["overall"]["frames"]["total"].get<double>(), 0);
}

// A session whose server is killed (kill -9) and started again on the same port: with
// reconnects allowed (the default) it comes back, its hello carrying the view, and gets a final
// frame; with --reconnect 0 the outage is an error.
json runThroughAServerDeath(const std::vector<std::string>& extra, int& code) {
    auto server = std::make_unique<ServerProcess>();
    const std::string port = std::to_string(server->port());
    TempDir dir("loadtest-death");
    std::vector<std::string> args{kLoadtest, url(*server), "--dataset", "ct", "--sessions", "1",
                                  "--duration", "4", "--size", "64x48", "--timeout", "5",
                                  "--session-prefix", "death", "--out", dir.file("d.json")};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p(args, {}, dir.file("stderr.txt"));
    std::this_thread::sleep_for(1500ms);
    EXPECT_EQ(server->stop(SIGKILL, 5s), -1); // killed by the signal
    server = std::make_unique<ServerProcess>(std::vector<std::string>{"--listen", "127.0.0.1:" + port});
    code = p.waitExit(30s);
    EXPECT_NE(code, -1) << p.stderrText();
    return readJson(dir.file("d.json"));
}

TEST(Loadtest, ASessionWhoseServerDiesReconnectsAndGetsItsPictureBack) {
    int code = -1;
    const json r = runThroughAServerDeath({}, code);
    EXPECT_EQ(code, 0);
    const json& s = r["sessions"][0];
    EXPECT_EQ(s["sessionId"], "death-0");
    EXPECT_EQ(s["errors"]["count"], 0) << s["errors"].dump();
    EXPECT_TRUE(s["completed"].get<bool>());
    ASSERT_EQ(s["reconnects"].size(), 1u) << s["reconnects"].dump();
    const json& back = s["reconnects"][0];
    EXPECT_FALSE(back["finalMs"].is_null()) << back.dump();
    EXPECT_LE(back["readyMs"].get<double>(), back["firstFrameMs"].get<double>());
    EXPECT_LE(back["firstFrameMs"].get<double>(), back["finalMs"].get<double>());
    EXPECT_EQ(r["overall"]["reconnects"], 1);
    EXPECT_EQ(r["overall"]["reconnectFinalMs"]["count"], 1);
}

TEST(Loadtest, WithoutReconnectsALostServerIsAnError) {
    int code = -1;
    const json r = runThroughAServerDeath({"--reconnect", "0"}, code);
    const json& s = r["sessions"][0];
    EXPECT_TRUE(s["reconnects"].empty());
    EXPECT_GE(s["errors"]["count"].get<int>(), 1);
    EXPECT_FALSE(s["completed"].get<bool>());
}

TEST(Loadtest, NoServerIsAnErrorInTheReport) {
    TempDir dir("loadtest-none");
    // A port nobody listens on: bind one, read its number, close it.
    boost::asio::io_context io;
    boost::asio::ip::tcp::acceptor a(io, {boost::asio::ip::make_address("127.0.0.1"), 0});
    const auto port = a.local_endpoint().port();
    a.close();
    const std::string path = dir.file("p.json");
    writeText(path, R"([{"timeMs": 0, "view": {"method": "linear"}}, {"timeMs": 100}])");
    const Outcome o = loadtest({"ws://127.0.0.1:" + std::to_string(port), "--dataset", "ct",
                                "--sessions", "2", "--duration", "1", "--path", path, "--timeout",
                                "2", "--out", dir.file("n.json")});
    EXPECT_EQ(o.code, 1) << o.err;
    const json r = readJson(dir.file("n.json"));
    EXPECT_EQ(r["overall"]["errors"]["byKind"]["connect"], 2) << r["overall"]["errors"].dump();
    // Without --path the description is fetched first: one line that says what to do.
    const Outcome d = loadtest({"ws://127.0.0.1:" + std::to_string(port), "--dataset", "ct",
                                "--duration", "1", "--timeout", "2", "--out", dir.file("d.json")});
    EXPECT_EQ(d.code, 1);
    EXPECT_NE(d.err.find("is svr-server running there?"), std::string::npos) << d.err;
}

// The token goes in the hello and the Authorization header, from --token or SVR_TOKEN.
TEST(Loadtest, TokenFromTheOptionOrTheEnvironment) {
    ServerProcess server({"--token", "s3cret"});
    TempDir dir("loadtest-token");
    const std::vector<std::string> args = {
        url(server), "--dataset", "labels", "--sessions",      "1", "--duration", "1",
        "--size",    "48x48",     "--out",  dir.file("t.json")};
    const Outcome none = loadtest(args);
    EXPECT_EQ(none.code, 1);
    EXPECT_NE(none.err.find("give --token or set SVR_TOKEN"), std::string::npos) << none.err;
    std::vector<std::string> withOption = args;
    withOption.insert(withOption.end(), {"--token", "s3cret"});
    EXPECT_EQ(loadtest(withOption).code, 0);
    EXPECT_EQ(readJson(dir.file("t.json"))["overall"]["errors"]["count"], 0);
    const Outcome fromEnv = loadtest(args, 60s, 0ms, "s3cret");
    EXPECT_EQ(fromEnv.code, 0) << fromEnv.err;
    EXPECT_GT(readJson(dir.file("t.json"))["overall"]["frames"]["total"].get<int>(), 0);
}

TEST(Loadtest, BadOptionsExitTwoWithOneLine) {
    TempDir dir("loadtest-bad");
    const std::string out = dir.file("r.json");
    const std::string ws = "ws://127.0.0.1:9";
    const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
        {{ws, "--dataset", "ct", "--duration", "1"}, "--out"},
        {{ws, "--dataset", "ct", "--sessions", "0", "--out", out}, "--sessions must be 1..256"},
        {{ws, "--dataset", "ct", "--sessions", "257", "--out", out}, "--sessions must be 1..256"},
        {{ws, "--dataset", "ct", "--duration", "601", "--out", out}, "--duration"},
        {{ws, "--dataset", "ct", "--duration", "nan", "--out", out}, "--duration"},
        {{ws, "--dataset", "ct", "--size", "0x5", "--out", out}, "--size"},
        {{ws, "--dataset", "ct", "--frobnicate", "1", "--out", out}, "unknown option --frobnicate"},
        {{ws, "--dataset", "ct", "--sweep", "4,2", "--out", out}, "--sweep"},
        {{ws, "--dataset", "ct", "--capacity-fps", "30", "--out", out}, "give --sweep"},
        // 64 sessions 250 ms apart on a path of about 8.6 s: the last would start after 2 s.
        {{ws, "--dataset", "ct", "--sessions", "64", "--duration", "2", "--path",
          SVR_SOURCE_DIR "/client/paths/cranium-orbit.json", "--out", out}, "give a longer --duration"},
        {{ws, "--dataset", "ct", "--sweep", "2,4", "--capacity-p99", "0", "--out", out}, "--capacity-p99"},
        {{ws, "--dataset", "ct", "--sweep", "2,4", "--capacity-fps", "nan", "--out", out}, "--capacity-fps"},
        {{ws, "--dataset", "ct", "--settings", "[1]", "--out", out}, "--settings"},
        {{ws, "--dataset", "ct", "--path", dir.file("missing.json"), "--out", out}, "missing.json"},
        {{"ftp://127.0.0.1:1", "--dataset", "ct", "--out", out}, "only ws://"},
        {{"127.0.0.1:8080", "--dataset", "ct", "--out", out}, "not a URL"},
        {{"ws://10.1.2.3:8080", "--dataset", "ct", "--out", out}, "not a loopback address"},
        {{"ws://example.org:8080", "--dataset", "ct", "--out", out}, "--allow-remote"},
        {{"make-path", "--kind", "spiral", "--dims", "8x8x8", "-o", out}, "--kind"},
        {{"make-path", "-o", out}, "give one of --dims"},
    };
    for (const auto& [args, says] : cases) {
        const Outcome o = loadtest(args, 20s);
        std::string all;
        for (const auto& a : args)
            all += a + " ";
        EXPECT_EQ(o.code, 2) << all << "\n" << o.err;
        EXPECT_NE(o.err.find(says), std::string::npos) << all << "\n" << o.err;
        EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << all << "\n" << o.err;
        EXPECT_EQ(o.err.rfind("svr-loadtest", 0), 0u) << o.err;
    }
    EXPECT_FALSE(std::filesystem::exists(out));
    const Outcome help = loadtest({"--help"});
    EXPECT_EQ(help.code, 0);
    EXPECT_NE(help.out.find("--sessions"), std::string::npos);
}

TEST(Loadtest, MakePathWritesAPathTheParserTakes) {
    TempDir dir("loadtest-path");
    const Outcome o =
        loadtest({"make-path", "--dims", "256x256x108", "--spacing", "0.957031,0.957031,1.5",
                  "--bursts", "2", "--steps", "10", "-o", dir.file("orbit.json")});
    ASSERT_EQ(o.code, 0) << o.err;
    const client::CameraPath p = client::loadCameraPath(dir.file("orbit.json"));
    EXPECT_EQ(p.viewCount(), 20u);
    const Outcome z = loadtest(
        {"make-path", "--kind", "zoom-pan", "--dims", "64x64x64", "-o", dir.file("zoom.json")});
    ASSERT_EQ(z.code, 0) << z.err;
    EXPECT_EQ(client::loadCameraPath(dir.file("zoom.json")).viewCount(), 240u);
}

} // namespace
} // namespace svr::test
