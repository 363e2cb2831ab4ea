// The svr-server process: bad options (one line, exit 2), graceful shutdown on SIGTERM and
// SIGINT (exit 0 within 2 s, also with renders in flight), a full render queue (503), and the
// Python example of docs/PROTOCOL.md run against the server.
#include "server_fixture.h"

#include <atomic>
#include <future>

#include <nlohmann/json.hpp>

#include "image/image.h"

namespace svr::test {
namespace {

struct Outcome {
    int exitCode = -1;
    std::string stdoutText, stderrText;
};

// Runs a program to its end (at most `limit`).
Outcome runProgram(std::vector<std::string> args, std::vector<std::string> env = {},
                   std::chrono::milliseconds limit = 60s) {
    TempDir dir("server-run");
    Process p(args, env, dir.file("stderr.txt"));
    Outcome o;
    for (;;) {
        std::string line = p.readLine(limit);
        if (line.empty()) break;
        o.stdoutText += line + "\n";
    }
    o.exitCode = p.waitExit(limit);
    o.stderrText = p.stderrText();
    return o;
}

TEST(ServerProcess, BadOptionsSayWhatAndExit2) {
    const std::string data = testDataDir();
    const std::vector<std::vector<std::string>> cases = {
        {},
        {"--data"},
        {"--data", data, "--listen", "nonsense"},
        {"--data", data, "--listen", "127.0.0.1:70000"},
        {"--data", data, "--listen", "999.1.1.1:0"},
        {"--data", data, "--backend", "gpu"},
        {"--data", data, "--max-sessions", "0"},
        {"--data", data, "--io-threads", "-1"},
        {"--data", data, "--host-cache", "lots"},
        {"--data", data, "--allow-origin", "example.com"},
        {"--data", data, "--token", ""},
        {"--data", data, "--web", "/nonexistent/web"},
        {"--data", "/nonexistent/data", "--listen", "127.0.0.1:0"},
        {"--data", data, "--frobnicate", "1"},
        {"--data", data, "stray"},
    };
    for (const auto& c : cases) {
        std::vector<std::string> args{kServerBinary};
        args.insert(args.end(), c.begin(), c.end());
        Outcome o = runProgram(args);
        std::string joined;
        for (const auto& a : c)
            joined += a + " ";
        EXPECT_EQ(o.exitCode, 2) << joined << "\n" << o.stderrText;
        EXPECT_EQ(o.stderrText.rfind("svr-server: ", 0), 0u) << joined << ": " << o.stderrText;
        EXPECT_EQ(o.stdoutText.find("listening"), std::string::npos) << joined;
    }
}

TEST(ServerProcess, HelpPrintsUsage) {
    Outcome o = runProgram({kServerBinary, "--help"});
    EXPECT_EQ(o.exitCode, 0);
    EXPECT_NE(o.stdoutText.find("usage: svr-server --data DIR"), std::string::npos);
}

TEST(ServerProcess, ListenInUseIsAClearError) {
    ServerProcess first;
    Outcome o = runProgram({kServerBinary, "--data", testDataDir(), "--listen",
                            "127.0.0.1:" + std::to_string(first.port()), "--backend", "cpu"});
    EXPECT_EQ(o.exitCode, 2);
    EXPECT_NE(o.stderrText.find("cannot listen on 127.0.0.1:"), std::string::npos) << o.stderrText;
}

TEST(ServerProcess, AutoBackendFallsBackToTheCpu) {
    TempDir dir("server-auto");
    Process p({kServerBinary, "--data", testDataDir(), "--listen", "127.0.0.1:0"}, {},
              dir.file("stderr.txt"));
    std::string line = p.readLine(30s);
    ASSERT_EQ(line.rfind("svr-server listening on http://127.0.0.1:", 0), 0u) << p.stderrText();
    std::string backend = p.readLine(30s);
    EXPECT_NE(backend.find("backend "), std::string::npos) << backend;
    ::kill(p.pid(), SIGTERM);
    EXPECT_EQ(p.waitExit(10s), 0);
}

TEST(ServerProcess, SigtermExitsZeroWithinTwoSeconds) {
    ServerProcess server;
    ASSERT_EQ(httpGet(server.port(), "/healthz").result_int(), 200u);
    HttpConnection idle(server.port()); // an idle keep-alive connection does not hold it up
    EXPECT_EQ(server.stop(SIGTERM, 2s), 0) << server.log();
}

TEST(ServerProcess, SigintExitsZeroWithinTwoSeconds) {
    ServerProcess server;
    EXPECT_EQ(server.stop(SIGINT, 2s), 0) << server.log();
}

// Renders in flight when SIGTERM comes: each client gets an answer (the image, or 503 for a
// cancelled frame), never a hang, and the process exits 0 within 2 s.
TEST(ServerProcess, SigtermWithRendersInFlight) {
    ServerProcess server({"--concurrent-frames", "1"});
    const unsigned short port = server.port();
    const std::string body = R"({"dataset": "ct", "size": [2048, 2048], "tolerance": 0})";
    std::vector<std::future<unsigned>> answers;
    for (int i = 0; i < 3; ++i)
        answers.push_back(std::async(std::launch::async, [port, body] {
            try {
                return httpPost(port, "/api/v1/render", body).result_int();
            } catch (const std::exception&) {
                return 0u; // connection closed without an answer
            }
        }));
    // Wait until the server has the renders (each shows up as a queued or running job).
    for (int tries = 0; tries < 500; ++tries) {
        const std::string m = httpGet(port, "/metrics").body();
        if (m.find("svr_render_queue 2") != std::string::npos) break;
        std::this_thread::sleep_for(10ms);
    }
    EXPECT_EQ(server.stop(SIGTERM, 2s), 0) << server.log();
    for (auto& a : answers) {
        unsigned status = a.get();
        EXPECT_TRUE(status == 200u || status == 503u) << status;
    }
}

// With one worker busy on a large frame, more requests than the queue holds get 503 at once.
TEST(ServerProcess, FullRenderQueueIs503) {
    ServerProcess server({"--concurrent-frames", "1", "--max-sessions", "1"}); // queue of 32
    const unsigned short port = server.port();
    const std::string body = R"({"dataset": "ct", "size": [2048, 2048], "tolerance": 0})";
    std::vector<std::unique_ptr<HttpConnection>> connections;
    for (int i = 0; i < 40; ++i)
        connections.push_back(std::make_unique<HttpConnection>(port));
    std::vector<std::future<unsigned>> answers;
    for (auto& c : connections)
        answers.push_back(std::async(std::launch::async, [&c, body] {
            try {
                return c->exchange(makeRequest(http::verb::post, "/api/v1/render", body))
                    .result_int();
            } catch (const std::exception&) {
                return 0u;
            }
        }));
    // The refusals come at once; the rest wait for the worker, so stop the server then.
    int busy = 0;
    std::vector<bool> taken(answers.size(), false);
    const auto deadline = std::chrono::steady_clock::now() + 30s;
    while (busy == 0 && std::chrono::steady_clock::now() < deadline) {
        for (std::size_t i = 0; i < answers.size(); ++i)
            if (!taken[i] && answers[i].wait_for(1ms) == std::future_status::ready) {
                taken[i] = true;
                const unsigned status = answers[i].get();
                EXPECT_TRUE(status == 200u || status == 503u) << status;
                busy += status == 503u;
            }
    }
    EXPECT_GE(busy, 1);
    EXPECT_EQ(server.stop(SIGTERM, 2s), 0) << server.log();
    for (auto& a : answers)
        if (a.valid()) { // not taken yet
            unsigned status = a.get();
            EXPECT_TRUE(status == 200u || status == 503u) << status;
        }
}

// docs/PROTOCOL.md's Python example (standard library only) against the real server.
TEST(ServerProcess, PythonExampleRenders) {
    if (::access("/usr/bin/python3", X_OK) != 0) GTEST_SKIP() << "no python3";
    ServerProcess server({"--token", "py-token"});
    TempDir dir("server-python");
    const std::string script = SVR_SOURCE_DIR "/scripts/examples/render.py";
    const std::string url = "http://127.0.0.1:" + std::to_string(server.port());
    Outcome o = runProgram({"/usr/bin/python3", script, "--url", url, "--dataset", "ct", "--size",
                            "64x48", "-o", dir.file("out.png")},
                           {"SVR_TOKEN=py-token"});
    ASSERT_EQ(o.exitCode, 0) << o.stderrText;
    Image8 image = readPng(dir.file("out.png"));
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    EXPECT_TRUE(nlohmann::json::parse(o.stdoutText)["final"].get<bool>()) << o.stdoutText;
    // The JPEG form, and a clear error for a dataset that is not there.
    o = runProgram({"/usr/bin/python3", script, "--url", url, "--dataset", "ct", "--format", "jpeg",
                    "--quality", "80", "-o", dir.file("out.jpg")},
                   {"SVR_TOKEN=py-token"});
    EXPECT_EQ(o.exitCode, 0) << o.stderrText;
    o = runProgram(
        {"/usr/bin/python3", script, "--url", url, "--dataset", "nosuch", "-o", dir.file("x.png")},
        {"SVR_TOKEN=py-token"});
    EXPECT_EQ(o.exitCode, 1);
    EXPECT_NE(o.stderrText.find("404"), std::string::npos) << o.stderrText;
}

} // namespace
} // namespace svr::test
