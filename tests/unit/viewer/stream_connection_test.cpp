// The network thread against the real svr-server: hello and ready, inputs answered with their
// clientTime, reconnection to a restarted server with the state in the hello, 1008 not
// retried, and a closed port failing at once when reconnecting is off.
#include <gtest/gtest.h>

#include <condition_variable>
#include <mutex>

#include <boost/asio/ip/tcp.hpp>

#include "client/core/stream_frame.h"
#include "client/viewer/stream_connection.h"
#include "server_fixture.h"

namespace svr::client {
namespace {

using namespace std::chrono_literals;
using svr::test::ServerProcess;

// Collects what the connection's handlers see, and waits for it.
struct Events {
    std::mutex mutex;
    std::condition_variable changed;
    std::vector<nlohmann::json> texts;
    std::vector<FrameMessage> frames;
    std::vector<LinkEvent> states;

    StreamHandlers handlers() {
        return {[this](const nlohmann::json& m) { add([&] { texts.push_back(m); }); },
                [this](std::string&& b) { add([&] { frames.push_back(parseFrameMessage(b)); }); },
                [this](const LinkEvent& e) { add([&] { states.push_back(e); }); }};
    }
    template <class F> void add(F&& f) {
        std::lock_guard<std::mutex> lock(mutex);
        f();
        changed.notify_all();
    }
    template <class P> bool waitFor(P done, std::chrono::milliseconds limit = 20s) {
        std::unique_lock<std::mutex> lock(mutex);
        return changed.wait_for(lock, limit, [&] { return done(); });
    }
    int count(LinkState s) {
        int n = 0;
        for (const LinkEvent& e : states)
            n += e.state == s;
        return n;
    }
    int readies() {
        int n = 0;
        for (const auto& t : texts)
            n += t.value("type", "") == "ready";
        return n;
    }
};

ServerAddress local(unsigned short port) {
    return parseServerUrl("ws://127.0.0.1:" + std::to_string(port));
}

nlohmann::json hello() {
    return {{"dataset", "ct"}, {"view", {{"size", {64, 48}}}}, {"settings", {{"stillDelayMs", 0}}}};
}

TEST(StreamConnection, InputsAreNumberedAndAnsweredWithTheirTime) {
    ServerProcess server;
    Events events;
    StreamConnection c(local(server.port()), events.handlers(), {});
    c.setHello(hello());
    c.start();
    ASSERT_TRUE(events.waitFor([&] { return events.readies() == 1; }));
    EXPECT_TRUE(c.isOpen());
    std::uint64_t seq = 0;
    ASSERT_TRUE(c.sendInput({{"type", "method"}, {"method", "nearest"}}, &seq));
    EXPECT_EQ(seq, 2u); // the hello was 1
    ASSERT_TRUE(events.waitFor([&] {
        for (const auto& f : events.frames)
            if (f.header.value("input", 0) == 2 && f.header.value("final", false)) return true;
        return false;
    })) << server.log();
    std::lock_guard<std::mutex> lock(events.mutex);
    for (const auto& f : events.frames)
        if (f.header.value("input", 0) == 2) {
            EXPECT_EQ(f.header["method"], "nearest");
            EXPECT_LE(f.header["clientTime"].get<double>(), StreamConnection::nowMs());
        }
}

TEST(StreamConnection, ReconnectsToARestartedServerWithTheStateInTheHello) {
    auto first = std::make_unique<ServerProcess>();
    const unsigned short port = first->port();
    Events events;
    StreamConnection c(local(port), events.handlers(), {});
    c.setHello(hello());
    c.start();
    ASSERT_TRUE(events.waitFor([&] { return events.readies() == 1; }));
    ASSERT_EQ(first->stop(SIGTERM, 5s), 0);
    first.reset();
    ASSERT_TRUE(events.waitFor([&] { return events.count(LinkState::Retrying) >= 1; }));
    EXPECT_FALSE(c.isOpen());
    EXPECT_FALSE(c.sendInput({{"type", "method"}, {"method", "linear"}})) << "dropped while closed";
    nlohmann::json next = hello();
    next["view"]["method"] = "linear"; // the client's state, as the next hello carries it
    c.setHello(next);
    ServerProcess second({"--listen", "127.0.0.1:" + std::to_string(port)});
    ASSERT_TRUE(events.waitFor([&] { return events.readies() == 2; }, 30s));
    std::lock_guard<std::mutex> lock(events.mutex);
    nlohmann::json lastReady;
    for (const auto& t : events.texts)
        if (t.value("type", "") == "ready") lastReady = t;
    EXPECT_EQ(lastReady["view"]["method"], "linear");
    EXPECT_GE(events.count(LinkState::Open), 2);
}

TEST(StreamConnection, AWrongTokenIsRefusedAndNotRetried) {
    ServerProcess server({"--token", "s3cret"});
    Events events;
    StreamConnection c(local(server.port()), events.handlers(), {});
    nlohmann::json h = hello();
    h["token"] = "wrong";
    c.setHello(h);
    c.start();
    ASSERT_TRUE(events.waitFor([&] { return events.count(LinkState::Refused) == 1; }));
    std::this_thread::sleep_for(800ms); // a retry would come after 0.4-0.6 s
    std::lock_guard<std::mutex> lock(events.mutex);
    EXPECT_EQ(events.count(LinkState::Connecting), 1);
    EXPECT_EQ(events.states.back().closeCode, 1008);
}

TEST(StreamConnection, AClosedPortFailsAtOnceWithoutReconnecting) {
    unsigned short port;
    {
        boost::asio::io_context ioc;
        boost::asio::ip::tcp::acceptor a(ioc, {boost::asio::ip::make_address("127.0.0.1"), 0});
        port = a.local_endpoint().port();
    } // closed: nothing listens there now
    Events events;
    StreamConnection c(local(port), events.handlers(), {false, 2000ms});
    c.setHello(hello());
    const auto start = std::chrono::steady_clock::now();
    c.start();
    ASSERT_TRUE(events.waitFor([&] { return events.count(LinkState::Failed) == 1; }, 5s));
    EXPECT_LT(std::chrono::steady_clock::now() - start, 3s);
    std::lock_guard<std::mutex> lock(events.mutex);
    EXPECT_NE(
        events.states.back().detail.find("cannot connect to 127.0.0.1:" + std::to_string(port)),
        std::string::npos)
        << events.states.back().detail;
}

} // namespace
} // namespace svr::client
