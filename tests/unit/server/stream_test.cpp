// The WebSocket stream against the real svr-server binary on a loopback port (CPU backend):
// interactive frames answer the latest input and a final frame follows; a transfer-function
// change reads no brick the cut holds; method and dataset switch mid-session; bad messages get
// an error and the session goes on; clients that stop reading or reset are dropped while the
// others are served; SIGTERM closes every session with going_away and exits 0.
#include <gtest/gtest.h>

#include <array>

#include <turbojpeg.h>

#include <sys/socket.h>

#include "server_fixture.h"
#include "stream_client.h"

namespace svr::test {
namespace {

using nlohmann::json;

json hello(const std::string& dataset, int w = 160, int h = 120, json settings = json::object()) {
    if (!settings.contains("stillDelayMs")) settings["stillDelayMs"] = 50;
    return json{{"type", "hello"}, {"dataset", dataset}, {"view", {{"size", {w, h}}}}, {"settings", settings}};
}

json camera(std::uint64_t seq, double azimuthStep) {
    const double a = 0.3 * azimuthStep;
    return json{{"type", "camera"}, {"seq", seq}, {"time", 1000.0 + double(seq)},
                {"camera", {{"position", {24 + 100 * std::cos(a), 20 + 100 * std::sin(a), 40}},
                            {"focalPoint", {24, 20, 16}}, {"viewUp", {0, 0, 1}}}}};
}

// Width and height of a JPEG.
std::pair<int, int> jpegSize(const std::string& bytes) {
    tjhandle d = tjInitDecompress();
    int w = 0, h = 0, sub = 0, cs = 0;
    int rc = tjDecompressHeader3(d, reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size(), &w, &h, &sub, &cs);
    tjDestroy(d);
    return rc == 0 ? std::pair{w, h} : std::pair{-1, -1};
}

StreamMessage expectReady(StreamClient& c, const std::string& dataset) {
    StreamMessage m = c.read();
    EXPECT_FALSE(m.binary);
    EXPECT_EQ(m.json.value("type", ""), "ready") << m.json.dump();
    EXPECT_EQ(m.json.value("dataset", ""), dataset);
    return m;
}

TEST(Stream, HelloGivesReadyThenAFinalFrameOfTheViewportSize) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct", 160, 120));
    expectReady(c, "ct");
    std::vector<StreamMessage> before;
    StreamMessage final = c.readUntilFinal(&before);
    EXPECT_EQ(final.json["format"], "jpeg");
    EXPECT_EQ(jpegSize(final.image), (std::pair{160, 120}));
    EXPECT_EQ(final.json["width"], 160);
    EXPECT_EQ(final.json["tau"], 1.0);
    EXPECT_TRUE(final.json["complete"].get<bool>());
    ASSERT_FALSE(before.empty()); // an interactive frame came first
    EXPECT_EQ(before.front().json["kind"], "interactive");
}

TEST(Stream, ABurstOfCameraUpdatesEndsWithAFinalFrameAnsweringTheLast) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct"));
    expectReady(c, "ct");
    c.readUntilFinal();
    for (std::uint64_t seq = 1; seq <= 12; ++seq) c.send(camera(seq, double(seq)));
    std::vector<StreamMessage> frames;
    const auto start = std::chrono::steady_clock::now();
    StreamMessage final = c.readUntilFinal(&frames);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(final.json["input"], 12);
    EXPECT_EQ(final.json["clientTime"], 1012.0);
    std::uint64_t last = 0, seqBefore = 0;
    for (const StreamMessage& f : frames) {
        if (!f.binary) continue;
        EXPECT_GE(f.json["input"].get<std::uint64_t>(), last) << "frames answer inputs in order";
        last = f.json["input"].get<std::uint64_t>();
        EXPECT_GT(f.json["seq"].get<std::uint64_t>(), seqBefore);
        seqBefore = f.json["seq"].get<std::uint64_t>();
        EXPECT_FALSE(f.json["final"].get<bool>());
    }
    EXPECT_LT(frames.size(), 40u) << "stale frames were queued instead of dropped";
    // Nothing follows the final frame while the view stays still.
    EXPECT_THROW(c.read(400ms), StreamTimeout);
    std::printf("burst of 12 camera updates: %zu frames then the final one after %.0f ms\n", frames.size(), ms);
}

TEST(Stream, ATransferFunctionChangeReadsNoBrickTheCutHolds) {
    ServerProcess server;
    StreamClient c(server.port());
    // Interactive and final frames at one tau, so the session's last cut is the next one's.
    c.send(hello("ct", 160, 120, {{"tauInteractive", 2}, {"tauStill", 2}, {"adaptive", false}}));
    expectReady(c, "ct");
    c.readUntilFinal();
    // A transfer function with these opacities and the given end colours.
    auto colours = [](std::uint64_t seq, std::array<double, 3> low, std::array<double, 3> high) {
        json points = {{-1000, low[0], low[1], low[2]}, {3000, high[0], high[1], high[2]}};
        return json{{"type", "transferFunction"}, {"seq", seq},
                    {"transferFunction", {{"colors", points},
                                          {"opacities", {{-1000, 0.0}, {200, 0.0}, {1200, 0.8}, {3000, 0.9}}}}}};
    };
    // The first change moves off the preset's opacities (its cut may need other bricks); the
    // second changes colours only, so the same bricks are visible.
    c.send(colours(1, {0.2, 0.2, 1.0}, {1.0, 0.3, 0.1}));
    c.readUntilFinal();
    c.send(colours(2, {1.0, 1.0, 1.0}, {0.0, 1.0, 0.0}));
    std::vector<StreamMessage> frames;
    StreamMessage final = c.readUntilFinal(&frames);
    frames.push_back(final);
    for (const StreamMessage& f : frames) {
        if (f.binary) {
            EXPECT_EQ(f.json["bricksLoaded"], 0) << f.json.dump();
        }
    }
    EXPECT_EQ(final.json["input"], 2);
}

TEST(Stream, AHeldInteractionStaysInteractiveUntilItsEnd) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct", 96, 64)); // stillDelayMs 50
    expectReady(c, "ct");
    c.readUntilFinal();
    c.send({{"type", "interaction"}, {"state", "start"}});
    c.send(camera(1, 1.0));
    // Held still for 12 still delays: interactive frames only, no refinement.
    const auto until = std::chrono::steady_clock::now() + std::chrono::milliseconds(600);
    int interactive = 0;
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - std::chrono::steady_clock::now());
        if (left.count() <= 0) break;
        try {
            StreamMessage m = c.read(left);
            ASSERT_TRUE(m.binary) << m.json.dump();
            EXPECT_EQ(m.json["kind"], "interactive");
            ++interactive;
        } catch (const StreamTimeout&) {
            break;
        }
    }
    EXPECT_GE(interactive, 1);
    c.send({{"type", "interaction"}, {"state", "end"}});
    EXPECT_EQ(c.readUntilFinal().json["input"], 1);
}

TEST(Stream, RefinementTakesAtMostThreePassesFromAHighInteractiveTau) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct", 96, 64, {{"tauInteractive", 64}, {"tauMax", 64}, {"adaptive", false}}));
    expectReady(c, "ct");
    std::vector<StreamMessage> before;
    StreamMessage final = c.readUntilFinal(&before);
    std::vector<double> refineTaus;
    for (const StreamMessage& m : before)
        if (m.binary && m.json["kind"] == "refine") refineTaus.push_back(m.json["tau"].get<double>());
    // 64 would halve through 32, 16, 8, 4, 2: the ladder starts at 8 × τ_still instead.
    EXPECT_EQ(refineTaus, (std::vector<double>{4.0, 2.0}));
    EXPECT_EQ(final.json["tau"], 1.0);
}

TEST(Stream, MethodAndDatasetSwitchMidSession) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct", 96, 64));
    expectReady(c, "ct");
    EXPECT_EQ(c.readUntilFinal().json["method"], "split");
    c.send({{"type", "method"}, {"seq", 1}, {"method", "linear"}});
    StreamMessage linear = c.readUntilFinal();
    EXPECT_EQ(linear.json["input"], 1);
    EXPECT_EQ(linear.json["method"], "linear"); // the header says what was drawn
    c.send({{"type", "dataset"}, {"seq", 2}, {"dataset", "labels"}});
    StreamMessage ready = expectReady(c, "labels");
    EXPECT_EQ(ready.json["volume"]["kind"], "label");
    StreamMessage final = c.readUntilFinal();
    EXPECT_EQ(final.json["input"], 2);
    EXPECT_EQ(jpegSize(final.image), (std::pair{96, 64}));
    // A dataset that does not exist: an error, and the session stays on labels.
    c.send({{"type", "dataset"}, {"seq", 3}, {"dataset", "../ct"}});
    StreamMessage error = c.read();
    EXPECT_EQ(error.json.value("type", ""), "error");
    c.send(camera(4, 1.0));
    EXPECT_EQ(c.readUntilFinal().json["input"], 4);
}

TEST(Stream, BadMessagesGetAnErrorAndTheSessionGoesOn) {
    ServerProcess server;
    StreamClient c(server.port());
    c.send(hello("ct", 64, 48));
    expectReady(c, "ct");
    c.readUntilFinal();
    const std::vector<std::string> bad = {
        "{not json",
        "[1, 2]",
        R"({"type": "warp"})",
        R"({"type": "camera", "seq": 5, "camera": {"position": [0, 0, 1e999]}})",
        R"({"type": "camera", "seq": 18446744073709551616, "camera": {}})",
        R"({"type": "camera", "camera": {"viewUp": [0, 0, 0]}})",
        R"({"type": "camera", "camera": {"position": [0, 0, 10], "focalPoint": [0, 0, 0], "viewUp": [0, 0, 1]}})",
        R"({"type": "camera", "camera": {"viewAngle": 180}})",
        R"({"type": "viewport", "width": 100000, "height": 100})",
        R"({"type": "viewport", "width": -5, "height": 100})",
        R"({"type": "settings", "settings": {"qualityStill": 101}})",
        R"({"type": "view", "view": {"tolerance": "fine"}})",
        R"({"type": "hello", "dataset": "ct"})",
    };
    for (const std::string& text : bad) {
        c.sendText(text);
        StreamMessage m = c.read();
        ASSERT_FALSE(m.closed) << text;
        EXPECT_FALSE(m.binary) << text;
        EXPECT_EQ(m.json.value("type", ""), "error") << text;
        EXPECT_FALSE(m.json.value("message", "").empty()) << text;
    }
    c.send(camera(30, 2.0));
    EXPECT_EQ(c.readUntilFinal().json["input"], 30);
}

TEST(Stream, TheHelloIsCheckedBeforeAnythingElse) {
    ServerProcess server({"--token", "s3cret"});
    {
        StreamClient c(server.port());
        c.send(camera(1, 1.0)); // not a hello
        StreamMessage m = c.read();
        ASSERT_TRUE(m.closed);
        EXPECT_EQ(m.closeCode, 1008);
    }
    {
        StreamClient c(server.port());
        c.send({{"type", "hello"}, {"dataset", "ct"}, {"token", "guess"}});
        StreamMessage m = c.read();
        ASSERT_TRUE(m.closed);
        EXPECT_EQ(m.closeCode, 1008);
    }
    {
        StreamClient c(server.port());
        c.send({{"type", "hello"}, {"dataset", "nothing-here"}, {"token", "s3cret"}});
        StreamMessage m = c.read();
        EXPECT_EQ(m.json.value("type", ""), "error");
        EXPECT_TRUE(c.read().closed);
    }
    {
        StreamClient c(server.port());
        c.sendText(std::string(2 << 20, ' ')); // over the 1 MiB message limit
        StreamMessage m = c.read();
        ASSERT_TRUE(m.closed);
        EXPECT_EQ(m.closeCode, 1009);
    }
    StreamClient good(server.port());
    json h = hello("ct", 64, 48);
    h["token"] = "s3cret";
    good.send(h);
    expectReady(good, "ct");
    EXPECT_TRUE(good.readUntilFinal().json["final"].get<bool>());
}

// The count of one labelled series in the server's /metrics, or 0.
double metric(int port, const std::string& series) {
    HttpResponse m = httpGet((unsigned short)port, "/metrics");
    const std::string& body = m.body();
    auto at = body.find("\n" + series + " ");
    return at == std::string::npos ? 0.0 : std::stod(body.substr(at + series.size() + 2));
}

TEST(Stream, ClientsThatStopReadingOrResetAreDroppedAndOthersServed) {
    ServerProcess server({"--write-timeout", "500"});
    // Stops reading: its frames (the final one a 2048^2 PNG) fill the socket buffers, and the
    // write deadline drops it.
    StreamClient stalled(server.port(), 4096);
    stalled.send(hello("ct", 2048, 2048, {{"qualityInteractive", 100}, {"qualityStill", 100}, {"stillFormat", "png"}}));
    for (std::uint64_t seq = 1; seq <= 5; ++seq) stalled.send(camera(seq, double(seq)));
    // Resets mid-frame: RST right after asking for a frame.
    {
        StreamClient reset(server.port());
        reset.send(hello("ct", 320, 240));
        linger hard{1, 0};
        ::setsockopt(reset.socket().native_handle(), SOL_SOCKET, SO_LINGER, &hard, sizeof hard);
        reset.socket().close();
    }
    // Meanwhile another session is served as usual.
    StreamClient good(server.port());
    good.send(hello("ct", 96, 64));
    expectReady(good, "ct");
    EXPECT_EQ(good.readUntilFinal().json["input"], 0);
    // The server gives up on the stalled client's write.
    const auto deadline = std::chrono::steady_clock::now() + 40s;
    while (metric(server.port(), "svr_errors_total{kind=\"write_timeout\"}") < 1 &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(100ms);
    EXPECT_GE(metric(server.port(), "svr_errors_total{kind=\"write_timeout\"}"), 1);
    // What the buffers still hold, then a closed stream or a reset.
    bool dropped = false;
    const auto drainUntil = std::chrono::steady_clock::now() + 20s;
    while (!dropped && std::chrono::steady_clock::now() < drainUntil) {
        try {
            dropped = stalled.read(5s).closed;
        } catch (const StreamTimeout&) {
            break; // connected and silent: not dropped
        } catch (const std::exception&) {
            dropped = true; // reset by the server
        }
    }
    EXPECT_TRUE(dropped);
    good.send(camera(1, 3.0));
    EXPECT_EQ(good.readUntilFinal().json["input"], 1);
    // Both are gone from the server: only the good session is left.
    EXPECT_EQ(metric(server.port(), "svr_stream_sessions"), 1);
}

// The dataset a session streams is rebuilt (renamed in, as svr-preprocess build --overwrite
// does) and then removed: the session goes on drawing the one it opened, a new session gets the
// rebuilt one, and once the folder is gone a new session is refused with a clear error.
TEST(Stream, ADatasetRebuiltOrRemovedUnderASessionLeavesItDrawing) {
    TempDir root("replaced-data");
    std::filesystem::copy(testDataDir() + "/ct", root.file("ct"), std::filesystem::copy_options::recursive);
    ServerProcess server({"--data", root.path()});
    StreamClient a(server.port());
    a.send(hello("ct", 96, 72));
    EXPECT_EQ(expectReady(a, "ct").json["volume"]["dims"][0], 48);
    a.readUntilFinal();
    // The rebuild: another dataset (the labels phantom, 32 wide) renamed over the folder.
    std::filesystem::copy(testDataDir() + "/labels", root.file("ct.new"), std::filesystem::copy_options::recursive);
    std::filesystem::rename(root.file("ct"), root.file("ct.gone"));
    std::filesystem::rename(root.file("ct.new"), root.file("ct"));
    std::filesystem::remove_all(root.file("ct.gone"));
    for (std::uint64_t seq = 1; seq <= 3; ++seq) a.send(camera(seq, double(seq)));
    StreamMessage f = a.readUntilFinal();
    EXPECT_EQ(f.json["input"], 3);
    StreamClient b(server.port());
    b.send(hello("ct", 96, 72));
    EXPECT_EQ(expectReady(b, "ct").json["volume"]["dims"][0], 32);
    b.readUntilFinal();
    // Removed: sessions on it draw on, a new one is refused.
    std::filesystem::remove_all(root.file("ct"));
    a.send(camera(4, 4.0));
    EXPECT_EQ(a.readUntilFinal().json["input"], 4);
    StreamClient c(server.port());
    c.send(hello("ct", 96, 72));
    StreamMessage refused = c.read();
    EXPECT_EQ(refused.json.value("type", ""), "error") << refused.json.dump();
    EXPECT_NE(refused.json.value("message", "").find("no dataset 'ct'"), std::string::npos)
        << refused.json.dump();
    EXPECT_EQ(httpGet(server.port(), "/healthz").result_int(), 200u);
}

TEST(Stream, SigtermClosesEverySessionWithGoingAwayAndExitsZero) {
    ServerProcess server;
    std::vector<std::unique_ptr<StreamClient>> clients;
    for (int i = 0; i < 4; ++i) {
        clients.push_back(std::make_unique<StreamClient>(server.port()));
        clients.back()->send(hello(i % 2 ? "labels" : "ct", 96, 64));
        expectReady(*clients.back(), i % 2 ? "labels" : "ct");
    }
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(server.stop(SIGTERM, 2000ms), 0);
    EXPECT_LT(std::chrono::steady_clock::now() - start, 2s);
    for (auto& c : clients) {
        int code = -1;
        for (int n = 0; n < 50 && code < 0; ++n) {
            StreamMessage m = c->read(2s);
            if (m.closed) code = m.closeCode;
        }
        EXPECT_EQ(code, 1001);
    }
}

} // namespace
} // namespace svr::test
