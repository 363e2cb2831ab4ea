#include "net/websocket_session.h"

#include <atomic>
#include <chrono>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>

#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

#include "core/error.h"
#include "net/security.h"
#include "net/stream_messages.h"
#include "render/view_json.h"

namespace svr::net {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace asio = boost::asio;
using Clock = std::chrono::steady_clock;

namespace {

constexpr auto kHelloTimeout = std::chrono::seconds(10);
// Refinement passes at most, the final one included (τ halves each pass).
constexpr int kRefineSteps = 3;
// An interaction held this long without input is taken as ended (its end message was lost).
constexpr auto kHeldInteractionTimeout = std::chrono::milliseconds(5000);
constexpr auto kCloseTimeout = std::chrono::seconds(1);
constexpr int kSendBuffer = 1 << 20;
constexpr int kFinalRetries = 2; // a final frame still missing bricks after this is sent as it is

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

class WebsocketSession;

// The live sessions of each server, for closeAllStreams.
struct SessionList {
    std::mutex mutex;
    std::map<const ServerContext*, std::map<std::uint64_t, std::weak_ptr<WebsocketSession>>>
        sessions;
    std::atomic<std::uint64_t> nextId{1};
};
SessionList& sessionList() {
    static SessionList list;
    return list;
}

class WebsocketSession : public std::enable_shared_from_this<WebsocketSession> {
public:
    WebsocketSession(beast::tcp_stream&& stream, ServerContext& context)
        : mWs(std::move(stream)), mContext(context), mStillTimer(mWs.get_executor()),
          mWriteTimer(mWs.get_executor()), mHelloTimer(mWs.get_executor()),
          mRetryTimer(mWs.get_executor()), mCloseTimer(mWs.get_executor()),
          mId(sessionList().nextId++) {}
    ~WebsocketSession() {
        --mContext.streamSessions; // reserved by the caller (reserveStreamSession)
        if (mWorker) mContext.workers.releaseSession(*mWorker);
        std::lock_guard<std::mutex> lock(sessionList().mutex);
        auto found = sessionList().sessions.find(&mContext);
        if (found != sessionList().sessions.end()) found->second.erase(mId);
    }

    void run(http::request<http::string_body> request) {
        {
            std::lock_guard<std::mutex> lock(sessionList().mutex);
            sessionList().sessions[&mContext][mId] = weak_from_this();
        }
        beast::get_lowest_layer(mWs).expires_never(); // the websocket's own timeouts take over
        // A bounded kernel send buffer: frames wait in the session's one latest slot, where a
        // newer frame replaces them, not in the kernel where they go stale; and a client that
        // stops reading blocks a write soon, so the write deadline finds it.
        beast::error_code ignored;
        beast::get_lowest_layer(mWs).socket().set_option(
            asio::socket_base::send_buffer_size(kSendBuffer), ignored);
        websocket::stream_base::timeout timeouts{};
        timeouts.handshake_timeout = std::chrono::seconds(30);
        // Beast pings at half the idle time; a client that answers nothing is dropped.
        timeouts.idle_timeout = mContext.options.pingInterval * 2;
        timeouts.keep_alive_pings = true;
        mWs.set_option(timeouts);
        mWs.set_option(websocket::stream_base::decorator(
            [](websocket::response_type& res) { res.set(http::field::server, "svr-server"); }));
        mWs.auto_fragment(false);
        mWs.read_message_max(mContext.options.maxWsMessage);
        mWs.async_accept(
            request, beast::bind_front_handler(&WebsocketSession::onAccept, shared_from_this()));
    }

    // From any thread: close with going_away (shutdown).
    void closeFromServer() {
        asio::post(mWs.get_executor(), [self = shared_from_this()] {
            self->close(websocket::close_code::going_away, "server shutting down");
        });
    }

private:
    struct Outgoing {
        std::shared_ptr<std::string> data;
        bool binary = false;
    };
    struct JobInfo {
        StreamFrameKind kind;
        float tau;
        std::uint64_t input;
        std::optional<double> clientTime;
        int quality;
        bool png;
        int width, height; // the image's, as rendered
        int viewportWidth, viewportHeight;
        Method method;
    };

    // ---- I/O ----

    void onAccept(beast::error_code ec) {
        if (ec) return fail(ec, "accept");
        mHelloTimer.expires_after(kHelloTimeout);
        mHelloTimer.async_wait([self = shared_from_this()](beast::error_code e) {
            if (!e && !self->mHello)
                self->close(websocket::close_code::policy_error, "no hello within 10 s");
        });
        doRead();
    }

    void doRead() {
        mWs.async_read(mBuffer,
                       beast::bind_front_handler(&WebsocketSession::onRead, shared_from_this()));
    }

    void onRead(beast::error_code ec, std::size_t) {
        if (ec) return fail(ec, "read");
        if (mClosing) return;
        if (!mWs.got_text()) {
            mBuffer.consume(mBuffer.size());
            sendText(errorMessage("binary messages are not accepted; send JSON text"));
            mContext.metrics.error("bad_message");
        } else {
            std::string text = beast::buffers_to_string(mBuffer.data());
            mBuffer.consume(mBuffer.size());
            handleText(text);
        }
        if (!mClosing) doRead();
    }

    void sendText(std::string text) {
        queue(Outgoing{std::make_shared<std::string>(std::move(text)), false}, false);
    }

    // Replaceable outputs (interactive and refinement frames) take the one "latest" slot; text
    // messages and final frames queue and are never dropped.
    void queue(Outgoing out, bool replaceable) {
        if (replaceable) {
            if (mLatest) mContext.metrics.dropped();
            mLatest = std::move(out);
        } else {
            if (out.binary && mLatest) { // a final frame makes the unsent older frame stale
                mLatest.reset();
                mContext.metrics.dropped();
            }
            mMust.push_back(std::move(out));
        }
        if (!mWriting) doWrite();
    }

    void doWrite() {
        if (mMust.empty() && !mLatest) {
            if (mCloseAfterWrites) startClose();
            return;
        }
        if (!mMust.empty()) {
            mWriteOut = std::move(mMust.front());
            mMust.pop_front();
        } else {
            mWriteOut = std::move(*mLatest);
            mLatest.reset();
        }
        mWriting = true;
        mWriteStart = Clock::now();
        mWs.binary(mWriteOut.binary);
        // Beast's idle timer counts reads only: a client that stops reading is dropped here.
        mWriteTimer.expires_after(mContext.options.writeTimeout);
        mWriteTimer.async_wait([self = shared_from_this()](beast::error_code e) {
            if (e) return;
            self->mContext.metrics.error("write_timeout");
            beast::error_code ignored;
            beast::get_lowest_layer(self->mWs).socket().close(ignored);
        });
        mWs.async_write(asio::buffer(*mWriteOut.data),
                        beast::bind_front_handler(&WebsocketSession::onWrite, shared_from_this()));
    }

    void onWrite(beast::error_code ec, std::size_t) {
        mWriteTimer.cancel();
        mWriting = false;
        mWriteOut = Outgoing{};
        if (ec) return fail(ec, "write");
        if (mWs.is_open()) mContext.metrics.sent(msSince(mWriteStart));
        doWrite();
    }

    void close(websocket::close_code code, std::string reason) {
        if (mClosing) return;
        mClosing = true;
        mCloseCode = code;
        mCloseReason = reason.substr(0, 120);
        mStillTimer.cancel();
        mRetryTimer.cancel();
        mHelloTimer.cancel();
        if (mToken) mToken->cancel();
        // Whatever does not get out in time is cut off.
        mCloseTimer.expires_after(kCloseTimeout);
        mCloseTimer.async_wait([self = shared_from_this()](beast::error_code e) {
            if (e) return;
            beast::error_code ignored;
            beast::get_lowest_layer(self->mWs).socket().close(ignored);
        });
        mMust.clear();
        mLatest.reset();
        if (mWriting)
            mCloseAfterWrites = true; // after the write in flight
        else
            startClose();
    }

    void startClose() {
        mCloseAfterWrites = false;
        mWs.async_close(
            websocket::close_reason(mCloseCode, mCloseReason),
            [self = shared_from_this()](beast::error_code) { self->mCloseTimer.cancel(); });
    }

    void fail(beast::error_code ec, const char* what) {
        mClosing = true;
        mStillTimer.cancel();
        mRetryTimer.cancel();
        mHelloTimer.cancel();
        mWriteTimer.cancel();
        if (mToken) mToken->cancel();
        if (ec == asio::error::operation_aborted || ec == websocket::error::closed) return;
        if (ec == websocket::error::message_too_big) mContext.metrics.error("message_too_big");
        (void)what;
    }

    // ---- messages ----

    void handleText(const std::string& text) {
        ClientMessage m;
        try {
            m = parseClientMessage(text);
        } catch (const Error& e) {
            mContext.metrics.error("bad_message");
            if (!mHello)
                return close(websocket::close_code::policy_error,
                             "the first message must be a hello");
            return sendText(errorMessage(e.what()));
        }
        if (!mHello && m.type != MessageType::Hello)
            return close(websocket::close_code::policy_error, "the first message must be a hello");
        try {
            switch (m.type) {
            case MessageType::Hello:
                return onHello(m);
            case MessageType::View:
                return onView(m);
            case MessageType::Settings:
                mSettings = applySettings(*m.settings, mSettings);
                return onInput(m);
            case MessageType::Dataset:
                return onDataset(m);
            case MessageType::Interaction:
                // While the user holds the view (between start and end) frames stay
                // interactive, as vtk.js RemoteView does; end refines at once.
                mInteracting = !m.interactionEnd;
                if (m.interactionEnd && mPhase == Phase::Moving) {
                    mStillTimer.cancel();
                    startRefinement();
                }
                return;
            }
        } catch (const Error& e) {
            mContext.metrics.error("bad_message");
            sendText(errorMessage(e.what(), m.seq));
        }
    }

    void onHello(const ClientMessage& m) {
        if (mHello) throw Error("message: hello was sent already");
        const std::string& token = mContext.options.token;
        if (!token.empty() && !constantTimeEquals(m.token, token)) {
            mContext.metrics.error("auth");
            return close(websocket::close_code::policy_error, "bad or missing token");
        }
        std::shared_ptr<Dataset> dataset;
        try {
            dataset = mContext.registry.open(m.dataset);
        } catch (const Error& e) {
            mContext.metrics.error("dataset");
            sendText(errorMessage(e.what(), m.seq));
            return close(websocket::close_code::policy_error, "unknown or unreadable dataset");
        }
        View view = defaultView(dataset->store->volume());
        StreamSettings settings = mSettings;
        if (m.view) view = parseView(*m.view, view, "hello.view");
        if (m.settings) settings = applySettings(*m.settings, settings);
        mHello = true;
        mHelloTimer.cancel();
        mDataset = std::move(dataset);
        mView = view;
        mSettings = settings;
        // The session stays on this worker: its frame context belongs to the worker's renderer.
        mWorker = &mContext.workers.placeSession();
        mFrameContext = mWorker->service.makeContext();
        sendText(readyMessage());
        onInput(m);
    }

    void onView(const ClientMessage& m) {
        mView = parseView(*m.view, mView, "message");
        onInput(m);
    }

    void onDataset(const ClientMessage& m) {
        std::shared_ptr<Dataset> dataset =
            mContext.registry.open(m.dataset); // throws: session goes on
        View view = defaultView(dataset->store->volume());
        view.width = mView.width;
        view.height = mView.height;
        if (m.view) view = parseView(*m.view, view, "message");
        mDataset = std::move(dataset);
        mView = view;
        sendText(readyMessage());
        onInput(m);
    }

    std::string readyMessage() const {
        const VolumeInfo& v = mDataset->store->volume();
        nlohmann::json j{{"type", "ready"},
                         {"session", mId},
                         {"server", mContext.name},
                         {"worker", mWorker->name},
                         {"dataset", mDataset->name},
                         {"volume",
                          {{"dims", v.dims},
                           {"spacing", v.spacing},
                           {"kind", v.kind == VolumeKind::Label ? "label" : "scalar"}}},
                         {"view", viewToJson(mView)},
                         {"settings", settingsToJson(mSettings)},
                         {"limits",
                          {{"maxImageSide", mContext.options.maxImageSide},
                           {"maxMessageBytes", mContext.options.maxWsMessage}}}};
        return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    }

    // ---- rendering: latest input wins ----

    enum class Phase { Moving, Refining, Done };

    void onInput(const ClientMessage& m) {
        // Without a sequence number the hello is input 0 and later inputs count up.
        mInput = m.seq ? *m.seq : m.type == MessageType::Hello ? 0 : mInput + 1;
        mClientTime = m.clientTime;
        mPhase = Phase::Moving;
        mFinalRetries = 0;
        mRetryTimer.cancel();
        if (mInFlight) {
            mDirty = true;
            // Refinement is stale now; an interactive frame is let finish, so a drag that sends
            // input faster than frames render still shows frames.
            if (mInFlightKind != StreamFrameKind::Interactive && mToken) mToken->cancel();
        } else {
            startFrame(StreamFrameKind::Interactive, mSettings.tauInteractive);
        }
        armStillTimer(std::chrono::milliseconds(mSettings.stillDelayMs), false);
    }

    // Refinement starts after stillDelayMs without input; while an interaction is held it waits
    // for the end, or until kHeldInteractionTimeout without input (a client that lost its end).
    void armStillTimer(std::chrono::milliseconds delay, bool held) {
        mStillTimer.expires_after(delay);
        mStillTimer.async_wait([self = shared_from_this(), delay, held](beast::error_code e) {
            if (e || self->mPhase != Phase::Moving) return;
            if (self->mInteracting && !held && delay < kHeldInteractionTimeout)
                return self->armStillTimer(
                    std::chrono::duration_cast<std::chrono::milliseconds>(kHeldInteractionTimeout - delay), true);
            self->mInteracting = false;
            self->startRefinement();
        });
    }

    void startRefinement() {
        mPhase = Phase::Refining;
        // The ladder starts at most kRefineSteps halvings above τ_still: when adaptive τ has
        // pushed τ_interactive up (a slow backend), passes at 32 or 16 would show little more
        // than the interactive frame and delay the final one.
        mRefineTau = std::min(mSettings.tauInteractive,
                              float(1 << kRefineSteps) * std::max(mSettings.tauStill, 1.f));
        if (!mInFlight) nextRefinement();
    }

    void nextRefinement() {
        const float next = std::max(mSettings.tauStill, mRefineTau * 0.5f);
        mRefineTau = next;
        startFrame(next <= mSettings.tauStill ? StreamFrameKind::Final : StreamFrameKind::Refine,
                   next);
    }

    void startFrame(StreamFrameKind kind, float tau) {
        if (mClosing) return;
        FrameJob job;
        job.dataset = mDataset;
        job.view = mView;
        job.view.tolerance = tau;
        if (kind == StreamFrameKind::Interactive && mSettings.resolutionScale < 1.f) {
            job.view.width =
                std::max(1, int(std::lround(float(mView.width) * mSettings.resolutionScale)));
            job.view.height =
                std::max(1, int(std::lround(float(mView.height) * mSettings.resolutionScale)));
        }
        // Interactive frames draw what is resident (ancestors for the rest); the others wait.
        job.options.waitForBricks = kind != StreamFrameKind::Interactive;
        const bool png = kind == StreamFrameKind::Final && mSettings.stillPng;
        job.format = png ? ImageFormat::Png : ImageFormat::Jpeg;
        job.quality = kind == StreamFrameKind::Interactive ? mSettings.qualityInteractive
                                                           : mSettings.qualityStill;
        job.cancel = std::make_shared<CancelToken>();
        job.context = mFrameContext;
        mToken = job.cancel;
        const JobInfo info{kind,        tau,         mInput,         mClientTime,
                           job.quality, png,         job.view.width, job.view.height,
                           mView.width, mView.height,   mView.method};
        mInFlight = true;
        mInFlightKind = kind;
        mDirty = false;
        auto self = shared_from_this();
        const bool queued = mWorker->service.submit(
            std::move(job), [self, info](std::exception_ptr error, EncodedFrame frame) {
                asio::post(self->mWs.get_executor(),
                           [self, info, error, frame = std::move(frame)]() mutable {
                               self->onFrame(error, std::move(frame), info);
                           });
            });
        if (!queued) { // the render queue is full: try again shortly
            mInFlight = false;
            mContext.metrics.error("busy");
            mRetryTimer.expires_after(std::chrono::milliseconds(20));
            mRetryTimer.async_wait([self, kind, tau](beast::error_code e) {
                if (!e && !self->mInFlight) self->startFrame(kind, tau);
            });
        }
    }

    void onFrame(std::exception_ptr error, EncodedFrame frame, const JobInfo& info) {
        mInFlight = false;
        mToken.reset();
        if (mClosing) return;
        if (error) {
            std::string message = "render failed";
            try {
                std::rethrow_exception(error);
            } catch (const std::exception& e) {
                message = std::string("render: ") + e.what();
            }
            mContext.metrics.error("render");
            sendText(errorMessage(message, info.input));
            if (mDirty)
                startFrame(StreamFrameKind::Interactive, mSettings.tauInteractive);
            else
                mPhase = Phase::Done; // the same view would fail again
            return;
        }
        if (frame.stats.cancelled) {
            mContext.metrics.cancelled();
        } else {
            const bool incompleteFinal = info.kind == StreamFrameKind::Final &&
                                         !frame.stats.final && mFinalRetries < kFinalRetries &&
                                         !mDirty;
            sendFrame(frame, info, incompleteFinal ? StreamFrameKind::Refine : info.kind);
            if (info.kind == StreamFrameKind::Interactive) adaptTau(frame);
            if (info.kind == StreamFrameKind::Final) {
                if (!incompleteFinal) {
                    if (!frame.stats.final)
                        sendText(nlohmann::json{
                            {"type", "notice"},
                            {"message", "the final frame misses " +
                                            std::to_string(frame.stats.bricksMissing) +
                                            " bricks: the view needs a coarser tolerance or a "
                                            "larger GPU pool"}}
                                     .dump());
                    if (!mDirty) mPhase = Phase::Done;
                } else if (!mDirty) {
                    ++mFinalRetries;
                    mRetryTimer.expires_after(std::chrono::milliseconds(10));
                    mRetryTimer.async_wait([self = shared_from_this()](beast::error_code e) {
                        if (!e && !self->mInFlight && self->mPhase == Phase::Refining)
                            self->startFrame(StreamFrameKind::Final, self->mSettings.tauStill);
                    });
                    return;
                }
            }
        }
        if (mDirty) return startFrame(StreamFrameKind::Interactive, mSettings.tauInteractive);
        if (mPhase == Phase::Refining) {
            if (frame.stats.cancelled && info.kind != StreamFrameKind::Interactive)
                mRefineTau = info.tau * 2.f;
            nextRefinement();
        }
    }

    void sendFrame(const EncodedFrame& frame, const JobInfo& info, StreamFrameKind kind) {
        FrameHeader h;
        h.seq = ++mFrameSeq;
        h.input = info.input;
        h.clientTime = info.clientTime;
        h.kind = kind;
        h.final = kind == StreamFrameKind::Final;
        h.complete = frame.stats.final;
        h.method = toString(info.method);
        h.tau = info.tau;
        const auto& levels = frame.stats.levelHistogram;
        int lo = -1, hi = -1;
        for (int l = 0; l < int(levels.size()); ++l)
            if (levels[std::size_t(l)] > 0) {
                if (lo < 0) lo = l;
                hi = l;
            }
        h.levelMin = std::max(lo, 0);
        h.levelMax = std::max(hi, 0);
        h.viewportWidth = info.viewportWidth;
        h.viewportHeight = info.viewportHeight;
        h.width = info.width;
        h.height = info.height;
        h.format = info.png ? "png" : "jpeg";
        h.quality = info.png ? 100 : info.quality;
        h.renderMs = frame.renderMs;
        h.encodeMs = frame.encodeMs;
        h.queueMs = frame.queueMs;
        h.bricksMissing = frame.stats.bricksMissing;
        h.bricksBroken = frame.stats.bricksBroken;
        h.bricksLoaded = frame.stats.bricksLoaded;
        h.problem = frame.stats.problem;
        const FrameKind metricKind = kind == StreamFrameKind::Final    ? FrameKind::Final
                                     : kind == StreamFrameKind::Refine ? FrameKind::Refine
                                                                       : FrameKind::Interactive;
        mContext.metrics.frame(metricKind, frame.renderMs, frame.encodeMs, frame.queueMs,
                               frame.bytes.size(), frame.stats.bricksLoaded,
                               frame.stats.bytesResident);
        queue(Outgoing{std::make_shared<std::string>(encodeFrame(h, frame.bytes)), true}, !h.final);
    }

    // Time-critical rendering: interactive τ follows the measured cost of recent frames.
    void adaptTau(const EncodedFrame& frame) {
        if (!mSettings.adaptive) return;
        const double cost = frame.renderMs + frame.encodeMs;
        float& tau = mSettings.tauInteractive;
        if (cost > mSettings.frameBudgetMs)
            tau = std::min(mSettings.tauMax, std::max(tau, 0.5f) * 1.5f);
        else if (cost < 0.5 * mSettings.frameBudgetMs)
            tau = std::max(mSettings.tauMin, tau / 1.25f);
    }

    websocket::stream<beast::tcp_stream> mWs;
    ServerContext& mContext;
    beast::flat_buffer mBuffer;
    asio::steady_timer mStillTimer, mWriteTimer, mHelloTimer, mRetryTimer, mCloseTimer;
    bool mInteracting = false; // between interaction start and end
    const std::uint64_t mId;

    // Output: one write in flight, then the queue, then the latest replaceable frame.
    std::deque<Outgoing> mMust;
    std::optional<Outgoing> mLatest;
    Outgoing mWriteOut;
    bool mWriting = false;
    Clock::time_point mWriteStart;
    bool mClosing = false, mCloseAfterWrites = false;
    websocket::close_code mCloseCode = websocket::close_code::normal;
    std::string mCloseReason;

    // Session state.
    bool mHello = false;
    std::shared_ptr<Dataset> mDataset;
    RenderWorker* mWorker = nullptr; // placed at the hello, for the session's life
    std::shared_ptr<FrameContext> mFrameContext;
    View mView;
    StreamSettings mSettings;
    std::uint64_t mInput = 0, mFrameSeq = 0;
    std::optional<double> mClientTime;
    Phase mPhase = Phase::Moving;
    float mRefineTau = 0;
    int mFinalRetries = 0;
    bool mInFlight = false, mDirty = false;
    StreamFrameKind mInFlightKind = StreamFrameKind::Interactive;
    std::shared_ptr<CancelToken> mToken;
};

} // namespace

void runWebsocketSession(beast::tcp_stream&& stream, ServerContext& context,
                         http::request<http::string_body> request) {
    std::make_shared<WebsocketSession>(std::move(stream), context)->run(std::move(request));
}

void closeAllStreams(ServerContext& context) {
    std::vector<std::shared_ptr<WebsocketSession>> live;
    {
        std::lock_guard<std::mutex> lock(sessionList().mutex);
        auto found = sessionList().sessions.find(&context);
        if (found == sessionList().sessions.end()) return;
        for (auto& [id, weak] : found->second)
            if (auto s = weak.lock()) live.push_back(std::move(s));
    }
    for (auto& s : live)
        s->closeFromServer();
}

} // namespace svr::net
