#include "loadtest/stream_session.h"

#include <boost/asio/connect.hpp>
#include <boost/beast/version.hpp>

#include "client/core/stream_frame.h"

namespace svr::loadtest {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxOutbox = 1024;

double numberOr(const json& j, const char* key, double fallback) {
    auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// The stream's request target, with the session id a proxy routes by (hash $arg_session).
std::string streamTarget(const std::string& sessionId) {
    return sessionId.empty() ? "/api/v1/stream" : "/api/v1/stream?session=" + sessionId;
}

} // namespace

StreamSession::StreamSession(net::io_context& io, const RunContext& run, SessionResult& result,
                             double startDelayMs)
    : mRun(run), mResult(result), mStartDelayMs(startDelayMs), mResolver(net::make_strand(io)),
      mStepTimer(mResolver.get_executor()), mWatchdog(mResolver.get_executor()),
      mRetryTimer(mResolver.get_executor()), mRecorder(result) {
    mRun.live->fetch_add(1);
    const Options& o = *mRun.options;
    mView = json{{"size", {o.width, o.height}}};
}

StreamSession::~StreamSession() {
    mRun.live->fetch_sub(1);
}

void StreamSession::start() {
    net::dispatch(mResolver.get_executor(), [self = shared_from_this()] {
        self->mPhaseSinceMs = self->mRun.msSinceStart();
        self->arm();
        self->connect();
    });
}

void StreamSession::connect() {
    if (mWs) { // the connection before: closed now, kept until its handlers have run
        beast::error_code ignored;
        beast::get_lowest_layer(*mWs).socket().close(ignored);
        mGivenUp.push_back(std::move(mWs));
    }
    mWs = std::make_unique<WebSocket>(mResolver.get_executor());
    ++mConnection;
    ++mConnectTries;
    mBuffer.consume(mBuffer.size());
    mOutbox.clear();
    mWriting = false;
    const Target& t = mRun.options->target;
    mResolver.async_resolve(
        t.host, std::to_string(t.port),
        beast::bind_front_handler(&StreamSession::onResolve, shared_from_this(), mConnection));
}

void StreamSession::onResolve(std::uint64_t connection, beast::error_code ec,
                              tcp::resolver::results_type results) {
    if (mPhase == Phase::Done || connection != mConnection) return;
    if (ec)
        return lost("connect", "cannot resolve " + mRun.options->target.host + ": " + ec.message());
    auto& stream = beast::get_lowest_layer(*mWs);
    stream.expires_after(std::chrono::milliseconds(int(mRun.options->timeoutS * 1000)));
    stream.async_connect(results, beast::bind_front_handler(&StreamSession::onConnect,
                                                            shared_from_this(), mConnection));
}

void StreamSession::onConnect(std::uint64_t connection, beast::error_code ec, tcp::endpoint) {
    if (mPhase == Phase::Done || connection != mConnection) return;
    if (ec)
        return lost("connect", "cannot connect to " + mRun.options->target.hostHeader() + ": " +
                                   ec.message() + " (is svr-server running there?)");
    auto& stream = beast::get_lowest_layer(*mWs);
    stream.expires_never(); // the WebSocket's own timeouts and the watchdog from here on
    beast::error_code ignored;
    stream.socket().set_option(tcp::no_delay(true), ignored);
    websocket::stream_base::timeout timeouts{};
    timeouts.handshake_timeout = std::chrono::milliseconds(int(mRun.options->timeoutS * 1000));
    timeouts.idle_timeout = websocket::stream_base::none(); // the watchdog knows what is expected
    timeouts.keep_alive_pings = false;
    mWs->set_option(timeouts);
    mWs->set_option(websocket::stream_base::decorator(
        [](websocket::request_type& r) { r.set(beast::http::field::user_agent, "svr-loadtest"); }));
    mWs->read_message_max(64u << 20);
    mWs->async_handshake(mRun.options->target.hostHeader(), streamTarget(mResult.sessionId),
                         beast::bind_front_handler(&StreamSession::onHandshake, shared_from_this(),
                                                   mConnection));
}

void StreamSession::onHandshake(std::uint64_t connection, beast::error_code ec) {
    if (mPhase == Phase::Done || connection != mConnection) return;
    if (ec) return lost("handshake", "the stream upgrade failed: " + ec.message());
    const double now = mRun.msSinceStart();
    if (mPhase == Phase::Reconnecting) {
        mRecorder.connectionRestarted();
    } else {
        mResult.connectedMs = now;
        mPhase = Phase::Hello;
        mPhaseSinceMs = now;
    }
    mLastMessageMs = now;
    sendHello(now);
    doRead();
}

void StreamSession::sendHello(double now) {
    const Options& o = *mRun.options;
    json hello{{"type", "hello"},  {"time", now},   {"dataset", o.dataset},
               {"view", mView},    {"client", "svr-loadtest"}};
    if (mPhase == Phase::Reconnecting && mResumePhase != Phase::Warmup) {
        // After the warm-up the hello is the next input: its final frame is the picture back.
        const bool inBurst = mRecorder.inBurst();
        hello["seq"] = mRecorder.viewSent(now);
        if (!inBurst) mRecorder.interactionEnd();
    } else {
        hello["seq"] = 0;
        mHelloSentMs = now;
        mRecorder.helloSent(now);
    }
    if (!o.settings.empty()) hello["settings"] = o.settings;
    if (!o.token.empty()) hello["token"] = o.token;
    send(hello.dump());
}

void StreamSession::doRead() {
    mWs->async_read(mBuffer, beast::bind_front_handler(&StreamSession::onRead, shared_from_this(),
                                                       mConnection));
}

void StreamSession::onRead(std::uint64_t connection, beast::error_code ec, std::size_t) {
    if (connection != mConnection) return;
    if (mPhase == Phase::Done || mPhase == Phase::Closing) {
        if (ec) { // our close was answered (or the socket was closed under it)
            if (mPhase == Phase::Closing)
                onClose(connection, ec == websocket::error::closed ? beast::error_code{} : ec);
            return;
        }
        mBuffer.consume(mBuffer.size());
        return doRead(); // late frames while closing: read on until the close answer
    }
    if (ec) {
        if (ec == websocket::error::closed) {
            const auto& reason = mWs->reason();
            // The server refused the session (a bad token or dataset, a policy): no reconnect.
            const bool refused = reason.code == websocket::close_code::policy_error ||
                                 reason.code == websocket::close_code::too_big ||
                                 reason.code == websocket::close_code::bad_payload;
            return lost("close",
                        "the server closed the stream (" + std::to_string(int(reason.code)) +
                            (reason.reason.empty() ? "" : ": " + std::string(reason.reason)) + ")",
                        refused);
        }
        return lost("read", "the stream failed: " + ec.message());
    }
    const double now = mRun.msSinceStart();
    mLastMessageMs = now;
    const std::string data = beast::buffers_to_string(mBuffer.data());
    mBuffer.consume(mBuffer.size());
    if (mWs->got_binary())
        onBinary(data, now);
    else
        onText(data, now);
    if (mPhase != Phase::Done && mPhase != Phase::Closing) doRead();
}

void StreamSession::onText(const std::string& text, double now) {
    const json j = json::parse(text, nullptr, false);
    if (j.is_discarded() || !j.is_object())
        return fail("protocol", "a text message that is not a JSON object");
    if (mPhase >= Phase::Replay) mResult.bytesReceived += text.size();
    const std::string type = j.value("type", "");
    if (type == "ready") {
        if (mPhase != Phase::Hello && mPhase != Phase::Reconnecting)
            return fail("protocol", "a ready message after the hello's");
        mResult.serverSession = int(numberOr(j, "session", -1));
        const std::string server = j.value("server", "");
        if (mResult.servers.empty() || mResult.servers.back() != server)
            mResult.servers.push_back(server);
        if (mPhase == Phase::Reconnecting) {
            mResult.reconnects.back().readyMs = now;
            mResult.reconnects.back().server = server;
            mPhase = mResumePhase;
            mConnectTries = 0;
            if (mPhase == Phase::Drain) mDrainUntilMs = std::max(mDrainUntilMs, now + mRun.options->drainS * 1000);
        } else {
            mPhase = Phase::Warmup;
        }
        mPhaseSinceMs = now;
    } else if (type == "error") {
        mResult.errors.push_back({now, "server", j.value("message", text)});
    } else if (type == "notice") {
        ++mResult.notices;
    }
}

void StreamSession::onBinary(const std::string& data, double now) {
    client::FrameMessage m;
    try {
        m = client::parseFrameMessage(data);
    } catch (const std::exception& e) {
        return fail("protocol", e.what());
    }
    if (mPhase == Phase::Hello || mPhase == Phase::Reconnecting)
        return fail("protocol", "a frame before the ready message");
    const std::string error =
        mRecorder.frameArrived(m, data.size(), now, mPhase >= Phase::Replay, mRun.options->decode);
    if (!error.empty()) return fail("protocol", error);
    if (!mResult.reconnects.empty()) {
        ReconnectRecord& r = mResult.reconnects.back();
        if (r.frameMs < 0) r.frameMs = now;
        if (r.finalMs < 0 && SessionRecorder::isFinal(m)) r.finalMs = now;
    }
    if (mPhase == Phase::Warmup && SessionRecorder::isFinal(m)) { // bricks loaded, buffers sized
        mResult.warmupMs = now - mHelloSentMs;
        mPhase = Phase::Replay;
        mPhaseSinceMs = now;
        mReplayStart = Clock::now() + std::chrono::microseconds(std::int64_t(mStartDelayMs * 1000));
        mResult.replayStartMs = now + mStartDelayMs;
        scheduleStep();
    }
    if (mPhase == Phase::Drain && mRecorder.finalForLast()) doClose();
}

void StreamSession::send(std::string text) {
    if (mPhase == Phase::Reconnecting && !mWs->is_open())
        return; // nothing to send it on yet: the hello will carry the view
    if (mOutbox.size() >= kMaxOutbox)
        return fail("write",
                    "the server took no input: " + std::to_string(kMaxOutbox) + " messages queued");
    mOutbox.push_back(std::move(text));
    if (!mWriting) doWrite();
}

void StreamSession::doWrite() {
    mWriting = true;
    mWs->text(true);
    mWs->async_write(net::buffer(mOutbox.front()),
                     beast::bind_front_handler(&StreamSession::onWrite, shared_from_this(),
                                               mConnection));
}

void StreamSession::onWrite(std::uint64_t connection, beast::error_code ec, std::size_t) {
    if (connection != mConnection) return;
    mWriting = false;
    if (mPhase == Phase::Done) return;
    if (ec) {
        if (mPhase == Phase::Closing) return;
        return lost("write", "sending to the server failed: " + ec.message());
    }
    mOutbox.pop_front();
    if (!mOutbox.empty()) return doWrite();
    if (mPhase == Phase::Closing)
        mWs->async_close(websocket::close_code::normal,
                         beast::bind_front_handler(&StreamSession::onClose, shared_from_this(),
                                                   mConnection));
}

void StreamSession::scheduleStep() {
    const auto& steps = mRun.path->steps;
    const double cycleMs = mRun.path->durationMs();
    if (mStep >= steps.size()) {
        mStep = 0;
        ++mCycle;
    }
    Clock::time_point when;
    if (cycleMs <= 0 && mCycle > 0) {
        when = mRun.deadline; // a path without duration is replayed once
    } else {
        const double ms = double(mCycle) * cycleMs + steps[mStep].timeMs;
        when = mReplayStart + std::chrono::microseconds(std::int64_t(ms * 1000));
    }
    mStepTimer.expires_at(std::min(when, mRun.deadline));
    mStepTimer.async_wait(beast::bind_front_handler(&StreamSession::onStep, shared_from_this()));
}

void StreamSession::onStep(beast::error_code ec) {
    const bool reconnecting = mPhase == Phase::Reconnecting && mResumePhase == Phase::Replay;
    if (ec || (mPhase != Phase::Replay && !reconnecting)) return;
    if (Clock::now() >= mRun.deadline || mRun.stop->load()) {
        if (!reconnecting) return beginDrain();
        mResumePhase = Phase::Drain; // the drain begins once the session is back
        mDrainUntilMs = mRun.msSinceStart() + mRun.options->drainS * 1000;
        return;
    }
    if (mCycle > 0 && mRun.path->durationMs() <= 0) return scheduleStep();
    const client::PathStep& step = mRun.path->steps[mStep];
    if (reconnecting) { // the view moves on; the hello (or the next step) sends it
        if (step.view) mView.merge_patch(*step.view);
    } else {
        sendStep(step, mRun.msSinceStart());
    }
    ++mStep;
    scheduleStep();
}

void StreamSession::sendStep(const client::PathStep& step, double now) {
    if (step.interaction && *step.interaction == "start") {
        mRecorder.interactionStart(now);
        send(json{{"type", "interaction"}, {"state", "start"}}.dump());
    }
    if (step.view) {
        mView.merge_patch(*step.view);
        const std::uint64_t seq = mRecorder.viewSent(now);
        send(json{{"type", "view"}, {"seq", seq}, {"time", now}, {"view", *step.view}}.dump());
    }
    if (step.interaction && *step.interaction == "end") {
        mRecorder.interactionEnd();
        send(json{{"type", "interaction"}, {"state", "end"}}.dump());
    }
}

void StreamSession::beginDrain() {
    if (mPhase != Phase::Replay) return;
    const double now = mRun.msSinceStart();
    mPhase = Phase::Drain;
    mPhaseSinceMs = now;
    mStepTimer.cancel();
    if (mRecorder
            .inBurst()) { // as a viewer does on pointer up: the last burst gets its final frame now
        mRecorder.interactionEnd();
        send(json{{"type", "interaction"}, {"state", "end"}}.dump());
    }
    mDrainUntilMs = now + mRun.options->drainS * 1000;
    if (mRecorder.finalForLast()) doClose();
}

void StreamSession::doClose() {
    if (mPhase == Phase::Closing || mPhase == Phase::Done) return;
    mPhase = Phase::Closing;
    mPhaseSinceMs = mRun.msSinceStart();
    mStepTimer.cancel();
    if (!mWriting)
        mWs->async_close(websocket::close_code::normal,
                         beast::bind_front_handler(&StreamSession::onClose, shared_from_this(),
                                                   mConnection));
}

void StreamSession::onClose(std::uint64_t connection, beast::error_code ec) {
    if (mPhase == Phase::Done || connection != mConnection) return;
    if (ec && ec != net::error::operation_aborted)
        mResult.errors.push_back(
            {mRun.msSinceStart(), "close", "closing the stream: " + ec.message()});
    mResult.completed = !ec;
    finish();
}

void StreamSession::arm() {
    mWatchdog.expires_after(std::chrono::milliseconds(100));
    mWatchdog.async_wait(beast::bind_front_handler(&StreamSession::onWatchdog, shared_from_this()));
}

void StreamSession::onWatchdog(beast::error_code ec) {
    if (ec || mPhase == Phase::Done) return;
    const double now = mRun.msSinceStart(), timeoutMs = mRun.options->timeoutS * 1000;
    const bool stop = mRun.stop->load();
    switch (mPhase) {
    case Phase::Connecting:
    case Phase::Hello:
    case Phase::Warmup:
        if (stop) return fail("stopped", "stopped before the replay began");
        if (now - mPhaseSinceMs > timeoutMs) {
            const char* what = mPhase == Phase::Connecting ? "no connection"
                               : mPhase == Phase::Hello    ? "no ready message"
                                                           : "no final frame for the hello";
            return fail("timeout",
                        std::string(what) + " within " + std::to_string(int(timeoutMs)) + " ms");
        }
        break;
    case Phase::Replay:
        if (stop) beginDrain();
        [[fallthrough]];
    case Phase::Drain:
        if (!mRecorder.finalForLast() && now - mLastMessageMs > timeoutMs)
            return fail("timeout", "no frame for " + std::to_string(int(timeoutMs)) +
                                       " ms while input " + std::to_string(mRecorder.lastInput()) +
                                       " waits for its final frame");
        if (mPhase == Phase::Drain && now > mDrainUntilMs)
            doClose(); // the report counts the missing final
        break;
    case Phase::Reconnecting:
        if (stop) return fail("stopped", "stopped while reconnecting");
        if (now - mLostMs > timeoutMs)
            return fail("reconnect", "the session was not back within " +
                                         std::to_string(int(timeoutMs)) + " ms of losing its server (" +
                                         mResult.reconnects.back().reason + ")");
        break;
    case Phase::Closing:
        if (now - mPhaseSinceMs > timeoutMs) {
            mResult.errors.push_back({now, "close", "the server did not answer the close in time"});
            beast::error_code ignored;
            beast::get_lowest_layer(*mWs).socket().close(ignored);
            return finish();
        }
        break;
    case Phase::Done:
        return;
    }
    arm();
}

void StreamSession::lost(const std::string& kind, const std::string& message, bool refused) {
    if (mPhase == Phase::Done) return;
    if (mPhase == Phase::Reconnecting) {
        if (refused) return fail(kind, message);
        return retryConnect(kind + ": " + message);
    }
    const bool established =
        mPhase == Phase::Warmup || mPhase == Phase::Replay || mPhase == Phase::Drain;
    if (!established || refused || mRun.stop->load() ||
        int(mResult.reconnects.size()) >= mRun.options->reconnects)
        return fail(kind, message);
    const double now = mRun.msSinceStart();
    ReconnectRecord record;
    record.lostMs = now;
    record.reason = kind + ": " + message;
    mResult.reconnects.push_back(record);
    mResumePhase = mPhase;
    mPhase = Phase::Reconnecting;
    mPhaseSinceMs = mLostMs = now;
    mConnectTries = 0;
    connect();
}

void StreamSession::retryConnect(const std::string& why) {
    // A proxy marks the dead server down after its first failure; a direct target may be
    // restarting. Tries back off from 50 ms to 1 s, until the watchdog's timeout.
    const int shift = std::min(mConnectTries, 5);
    mRetryTimer.expires_after(std::chrono::milliseconds(std::min(1000, 50 << shift)));
    mResult.reconnects.back().attempts = mConnectTries;
    mResult.reconnects.back().lastFailure = why;
    mRetryTimer.async_wait([self = shared_from_this()](beast::error_code ec) {
        if (!ec && self->mPhase == Phase::Reconnecting) self->connect();
    });
}

void StreamSession::fail(const std::string& kind, const std::string& message) {
    if (mPhase == Phase::Done) return;
    mResult.errors.push_back({mRun.msSinceStart(), kind, message});
    beast::error_code ignored;
    if (mWs) beast::get_lowest_layer(*mWs).socket().close(ignored);
    finish();
}

void StreamSession::finish() {
    mPhase = Phase::Done;
    mRecorder.finish();
    mResult.endMs = mRun.msSinceStart();
    mStepTimer.cancel();
    mWatchdog.cancel();
    mRetryTimer.cancel();
    mResolver.cancel();
}

} // namespace svr::loadtest
