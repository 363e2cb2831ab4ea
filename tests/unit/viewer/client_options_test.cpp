// svr-client's command line: the URL, the modes and their options; every mistake is one line
// saying what to type instead.
#include <gtest/gtest.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "client/viewer/client_options.h"

namespace svr::client {
namespace {

ClientOptions parse(std::initializer_list<const char*> args, const char* token = nullptr) {
    std::vector<const char*> argv{"svr-client"};
    argv.insert(argv.end(), args);
    return parseClientOptions(int(argv.size()), argv.data(), token);
}

std::string error(std::initializer_list<const char*> args) {
    try {
        parse(args);
    } catch (const std::exception& e) {
        return e.what();
    }
    return "";
}

TEST(ClientOptions, ServerUrls) {
    ServerAddress a = parseServerUrl("ws://127.0.0.1:8080");
    EXPECT_EQ(a.host, "127.0.0.1");
    EXPECT_EQ(a.port, 8080);
    EXPECT_EQ(a.streamPath(), "/api/v1/stream");
    a = parseServerUrl("ws://viewer.example.org/svr/api/v1/stream");
    EXPECT_EQ(a.port, 80);
    EXPECT_EQ(a.prefix, "/svr");
    EXPECT_EQ(a.streamPath(), "/svr/api/v1/stream");
    a = parseServerUrl("ws://[::1]:9000/");
    EXPECT_EQ(a.host, "::1");
    EXPECT_EQ(a.port, 9000);
    EXPECT_EQ(a.prefix, "");
    for (const char* bad : {"http://127.0.0.1:8080", "wss://h:1", "ws://", "ws://:80", "ws://h:0",
                            "ws://h:99999", "ws://h:x", "ws://h:80/?token=1"})
        EXPECT_THROW(parseServerUrl(bad), std::exception) << bad;
}

TEST(ClientOptions, EachClientHasItsOwnSessionIdOnTheStreamUrl) {
    ClientOptions a = parse({"ws://h:1/svr", "--dataset", "ct"});
    ClientOptions b = parse({"ws://h:1/svr", "--dataset", "ct"});
    EXPECT_NE(a.server.sessionId, b.server.sessionId);
    EXPECT_EQ(a.server.sessionId.size(), 18u);
    EXPECT_EQ(a.server.streamPath(), "/svr/api/v1/stream?session=" + a.server.sessionId);
}

TEST(ClientOptions, WindowAndHeadlessModes) {
    ClientOptions o = parse({"ws://h:1", "--dataset", "ct", "--size", "800x600", "--screenshot",
                             "s.png", "--exit-after-screenshot"});
    EXPECT_FALSE(o.headless);
    EXPECT_EQ(o.width, 800);
    EXPECT_EQ(o.screenshot, "s.png");
    EXPECT_TRUE(o.exitAfterScreenshot);
    o = parse({"ws://h:1", "--dataset", "ct", "--headless", "--path", "p.json", "--out", "d"},
              "env-token");
    EXPECT_TRUE(o.headless);
    EXPECT_EQ(o.width, 512); // the headless default
    EXPECT_EQ(o.token, "env-token");
    o = parse({"ws://h:1", "--dataset", "ct", "--token", "cli"}, "env-token");
    EXPECT_EQ(o.token, "cli");
    EXPECT_TRUE(parse({"--help"}).help);
}

TEST(ClientOptions, MistakesSayWhatToDo) {
    EXPECT_NE(error({"--dataset", "ct"}).find("URL is missing"), std::string::npos);
    EXPECT_NE(error({"ws://h:1"}).find("--dataset NAME is required"), std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--headless", "--out", "d"}).find("--path"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--headless", "--path", "p"}).find("--out"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--path", "p"}).find("add --headless"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--size", "0x10"}).find("1..4096"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--method", "cubic"})
                  .find("split, nearest or linear"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--timeout", "0"}).find("--timeout"),
              std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--frobnicate", "1"})
                  .find("unknown option --frobnicate"),
              std::string::npos);
    EXPECT_NE(
        error({"ws://h:1", "--dataset", "ct", "--exit-after-screenshot"}).find("--screenshot"),
        std::string::npos);
    EXPECT_NE(error({"ws://h:1", "--dataset", "ct", "--headless", "--path", "p", "--out", "d",
                     "--screenshot", "s"})
                  .find("needs the window"),
              std::string::npos);
}

} // namespace
} // namespace svr::client
