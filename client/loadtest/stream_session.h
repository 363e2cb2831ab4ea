// One stream session of the load test, as Beast's async clients are laid out: resolve,
// connect, handshake, hello, the warm-up (the hello's final frame), then the camera path
// replayed on a timer (looped, started `startDelayMs` after the warm-up) until the run's
// deadline, the drain (the last burst's final frame), and a clean close. Runs on its strand;
// every wait is bounded (Options::timeoutS), and a stop request (Ctrl-C) ends it early.
// The stream URL carries the session's id (?session=ID), by which a proxy keeps it on one
// server. A connection lost after the ready message (the server died or went away) is
// reconnected, up to Options::reconnects times: the session holds its view, so the new hello
// carries it and the new server (another one behind a proxy) draws the same picture; path
// steps due meanwhile only move the view. Each outage is a ReconnectRecord, not an error.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "client/core/camera_path.h"
#include "loadtest/options.h"
#include "loadtest/recorder.h"
#include "loadtest/results.h"

namespace svr::loadtest {

class StreamSession : public std::enable_shared_from_this<StreamSession> {
public:
    StreamSession(boost::asio::io_context& io, const RunContext& run, SessionResult& result,
                  double startDelayMs);
    ~StreamSession();
    StreamSession(const StreamSession&) = delete;
    StreamSession& operator=(const StreamSession&) = delete;
    void start();

private:
    enum class Phase { Connecting, Hello, Warmup, Replay, Drain, Reconnecting, Closing, Done };
    using WebSocket = boost::beast::websocket::stream<boost::beast::tcp_stream>;

    // Every handler of a connection carries its number: a handler of a connection given up
    // (after a reconnect) returns at once.
    void connect();
    void onResolve(std::uint64_t connection, boost::beast::error_code ec,
                   boost::asio::ip::tcp::resolver::results_type results);
    void onConnect(std::uint64_t connection, boost::beast::error_code ec,
                   boost::asio::ip::tcp::endpoint);
    void onHandshake(std::uint64_t connection, boost::beast::error_code ec);
    void sendHello(double now);
    void doRead();
    void onRead(std::uint64_t connection, boost::beast::error_code ec, std::size_t bytes);
    void onText(const std::string& text, double now);
    void onBinary(const std::string& data, double now);
    void send(std::string text);
    void doWrite();
    void onWrite(std::uint64_t connection, boost::beast::error_code ec, std::size_t);
    void scheduleStep();
    void onStep(boost::beast::error_code ec);
    void sendStep(const client::PathStep& step, double now);
    void beginDrain();
    void doClose();
    void onClose(std::uint64_t connection, boost::beast::error_code ec);
    void arm();
    void onWatchdog(boost::beast::error_code ec);
    // The connection failed: reconnect when the session may (established, reconnects left, not
    // stopping, and not refused by the server), else fail.
    void lost(const std::string& kind, const std::string& message, bool refused = false);
    void retryConnect(const std::string& why);
    void fail(const std::string& kind, const std::string& message);
    void finish();

    const RunContext& mRun;
    SessionResult& mResult;
    double mStartDelayMs;
    boost::asio::ip::tcp::resolver mResolver;
    std::unique_ptr<WebSocket> mWs;
    std::vector<std::unique_ptr<WebSocket>> mGivenUp; // closed, kept until their handlers ran
    std::uint64_t mConnection = 0;
    boost::beast::flat_buffer mBuffer;
    boost::asio::steady_timer mStepTimer, mWatchdog, mRetryTimer;
    std::deque<std::string> mOutbox;
    bool mWriting = false;
    Phase mPhase = Phase::Connecting;
    double mPhaseSinceMs = 0; // when the phase began (its own timeout)
    double mLastMessageMs = 0;
    double mHelloSentMs = 0;
    // The replay: step mStep of cycle mCycle, the path started at mReplayStart.
    Clock::time_point mReplayStart;
    std::size_t mStep = 0;
    std::uint64_t mCycle = 0;
    double mDrainUntilMs = 0;
    // The view as the server holds it: the hello's, with every view sent merged in.
    nlohmann::json mView;
    Phase mResumePhase = Phase::Replay; // where a reconnection goes back to
    double mLostMs = 0;
    int mConnectTries = 0;
    SessionRecorder mRecorder;
};

} // namespace svr::loadtest
