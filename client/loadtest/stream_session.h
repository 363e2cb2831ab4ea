// One stream session of the load test, as Beast's async clients are laid out: resolve,
// connect, handshake, hello, the warm-up (the hello's final frame), then the camera path
// replayed on a timer (looped, started `startDelayMs` after the warm-up) until the run's
// deadline, the drain (the last burst's final frame), and a clean close. Runs on its strand;
// every wait is bounded (Options::timeoutS), and a stop request (Ctrl-C) ends it early.
#pragma once

#include <atomic>
#include <chrono>
#include <deque>
#include <memory>
#include <string>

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
    enum class Phase { Connecting, Hello, Warmup, Replay, Drain, Closing, Done };

    void onResolve(boost::beast::error_code ec,
                   boost::asio::ip::tcp::resolver::results_type results);
    void onConnect(boost::beast::error_code ec, boost::asio::ip::tcp::endpoint);
    void onHandshake(boost::beast::error_code ec);
    void doRead();
    void onRead(boost::beast::error_code ec, std::size_t bytes);
    void onText(const std::string& text, double now);
    void onBinary(const std::string& data, double now);
    void send(std::string text);
    void doWrite();
    void onWrite(boost::beast::error_code ec, std::size_t);
    void scheduleStep();
    void onStep(boost::beast::error_code ec);
    void sendStep(const client::PathStep& step, double now);
    void beginDrain();
    void doClose();
    void onClose(boost::beast::error_code ec);
    void arm();
    void onWatchdog(boost::beast::error_code ec);
    void fail(const std::string& kind, const std::string& message);
    void finish();

    const RunContext& mRun;
    SessionResult& mResult;
    double mStartDelayMs;
    boost::asio::ip::tcp::resolver mResolver;
    boost::beast::websocket::stream<boost::beast::tcp_stream> mWs;
    boost::beast::flat_buffer mBuffer;
    boost::asio::steady_timer mStepTimer, mWatchdog;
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
    SessionRecorder mRecorder;
};

} // namespace svr::loadtest
