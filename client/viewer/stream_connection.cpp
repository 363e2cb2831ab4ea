#include "client/viewer/stream_connection.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <deque>
#include <optional>
#include <random>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>

namespace svr::client {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;

namespace {

constexpr double kBackoffFirstMs = 500;
constexpr double kBackoffMaxMs = 10000;

// Quiet errors: our own close, or the end of a stream we are tearing down.
bool quiet(beast::error_code ec) {
    return ec == net::error::operation_aborted || ec == websocket::error::closed;
}

} // namespace

std::string describe(const LinkEvent& e, const ServerAddress& server) {
    char text[64];
    switch (e.state) {
    case LinkState::Open:
        return "open";
    case LinkState::Connecting:
        return "connecting to " + server.hostHeader();
    case LinkState::Retrying:
        std::snprintf(text, sizeof text, "retrying in %.1f s", e.delayMs / 1000);
        return text;
    case LinkState::Refused:
    case LinkState::Failed:
        return "refused: " + e.detail;
    }
    return "?";
}

double StreamConnection::nowMs() {
    static const auto start = std::chrono::steady_clock::now();
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
        .count();
}

struct StreamConnection::Impl {
    net::io_context ioc{1};
    net::executor_work_guard<net::io_context::executor_type> work = net::make_work_guard(ioc);
    net::steady_timer retryTimer{ioc};
    std::shared_ptr<Session> session;
    std::mt19937 random{std::random_device{}()};
};

// One connection attempt and, once open, the stream: do_x/on_x pairs on the network thread.
class StreamConnection::Session : public std::enable_shared_from_this<Session> {
public:
    Session(StreamConnection& owner, net::io_context& ioc)
        : mOwner(owner), mResolver(ioc), mWs(ioc) {}

    void run() {
        mResolver.async_resolve(mOwner.mServer.host, std::to_string(mOwner.mServer.port),
                                beast::bind_front_handler(&Session::onResolve, shared_from_this()));
    }

    void write(std::string text) {
        if (mEnded) return;
        mQueue.push_back(std::move(text));
        if (mQueue.size() == 1 && mOpen) doWrite();
    }

    void close() {
        if (mEnded) return;
        mEnded = true;
        mResolver.cancel();
        if (!mOpen) return beast::get_lowest_layer(mWs).close();
        beast::get_lowest_layer(mWs).expires_after(std::chrono::seconds(1));
        mWs.async_close(websocket::close_code::normal,
                        [self = shared_from_this()](beast::error_code) {
                            beast::get_lowest_layer(self->mWs).close();
                        });
    }

private:
    void onResolve(beast::error_code ec, const tcp::resolver::results_type& results) {
        if (ec) return fail(ec, "cannot resolve " + mOwner.mServer.host);
        beast::get_lowest_layer(mWs).expires_after(mOwner.mPolicy.connectTimeout);
        beast::get_lowest_layer(mWs).async_connect(
            results, beast::bind_front_handler(&Session::onConnect, shared_from_this()));
    }

    void onConnect(beast::error_code ec, const tcp::endpoint&) {
        if (ec) return fail(ec, "cannot connect to " + mOwner.mServer.hostHeader());
        beast::get_lowest_layer(mWs).expires_after(mOwner.mPolicy.connectTimeout);
        mWs.read_message_max(64u << 20);
        mWs.async_handshake(mOwner.mServer.hostHeader(), mOwner.mServer.streamPath(),
                            beast::bind_front_handler(&Session::onHandshake, shared_from_this()));
    }

    void onHandshake(beast::error_code ec) {
        if (ec)
            return fail(ec, "the WebSocket upgrade of " + mOwner.mServer.streamPath() + " failed");
        beast::get_lowest_layer(mWs).expires_never();
        websocket::stream_base::timeout timeouts =
            websocket::stream_base::timeout::suggested(beast::role_type::client);
        timeouts.idle_timeout = std::chrono::seconds(40); // the server pings every 20 s
        timeouts.keep_alive_pings = true;
        mWs.set_option(timeouts);
        mWs.text(true);
        mOpen = true;
        nlohmann::json hello;
        {
            std::lock_guard<std::mutex> lock(mOwner.mHelloMutex);
            hello = mOwner.mHello;
        }
        hello["type"] = "hello";
        hello["seq"] = ++mOwner.mSeq;
        hello["time"] = nowMs();
        mQueue.push_front(hello.dump());
        doWrite();
        doRead();
    }

    void doWrite() {
        mWs.async_write(net::buffer(mQueue.front()),
                        beast::bind_front_handler(&Session::onWrite, shared_from_this()));
    }

    void onWrite(beast::error_code ec, std::size_t) {
        if (ec) return fail(ec, "writing to the stream failed");
        mQueue.pop_front();
        if (!mQueue.empty() && !mEnded) doWrite();
    }

    void doRead() {
        mWs.async_read(mBuffer, beast::bind_front_handler(&Session::onRead, shared_from_this()));
    }

    void onRead(beast::error_code ec, std::size_t) {
        if (ec) return fail(ec, "the stream ended");
        std::string data = beast::buffers_to_string(mBuffer.data());
        mBuffer.consume(mBuffer.size());
        if (mWs.got_binary()) {
            mOwner.mHandlers.onBinary(std::move(data));
        } else {
            nlohmann::json message = nlohmann::json::parse(data, nullptr, false);
            if (message.is_object()) { // the server sends JSON only; garbage is ignored
                if (message.value("type", "") == "ready") {
                    mOwner.mOpen = true;
                    mOwner.mAttempt = 0;
                    mOwner.mHandlers.onState({LinkState::Open, "", 0, 0, 0});
                }
                mOwner.mHandlers.onText(message);
            }
        }
        if (!mEnded) doRead();
    }

    void fail(beast::error_code ec, const std::string& what) {
        if (mEnded) return;
        mEnded = true;
        int code = 0;
        std::string why = what + ": " + ec.message();
        if (ec == websocket::error::closed || mWs.reason().code != websocket::close_code::none) {
            code = int(mWs.reason().code);
            why = "the server closed the stream (" + std::to_string(code) +
                  (mWs.reason().reason.empty() ? "" : ": " + std::string(mWs.reason().reason)) +
                  ")";
        } else if (quiet(ec)) {
            return;
        }
        beast::error_code ignored;
        beast::get_lowest_layer(mWs).socket().close(ignored);
        mOwner.onSessionEnded(this, why, code);
    }

    StreamConnection& mOwner;
    tcp::resolver mResolver;
    websocket::stream<beast::tcp_stream> mWs;
    beast::flat_buffer mBuffer;
    std::deque<std::string> mQueue;
    bool mOpen = false;
    bool mEnded = false;
};

StreamConnection::StreamConnection(ServerAddress server, StreamHandlers handlers,
                                   ConnectionPolicy policy)
    : mImpl(std::make_unique<Impl>()), mServer(std::move(server)), mHandlers(std::move(handlers)),
      mPolicy(policy) {}

StreamConnection::~StreamConnection() {
    stop();
}

void StreamConnection::setHello(nlohmann::json hello) {
    std::lock_guard<std::mutex> lock(mHelloMutex);
    mHello = std::move(hello);
}

void StreamConnection::start() {
    if (mThread.joinable()) return;
    net::post(mImpl->ioc, [this] { connect(); });
    mThread = std::thread([this] { mImpl->ioc.run(); });
}

void StreamConnection::stop() {
    if (mStopped.exchange(true) || !mThread.joinable()) return;
    net::post(mImpl->ioc, [this] {
        mOpen = false;
        mImpl->retryTimer.cancel();
        if (mImpl->session) mImpl->session->close();
        mImpl->session.reset();
        mImpl->work.reset(); // run() returns once the close is done
    });
    mThread.join();
}

void StreamConnection::connect() {
    if (mStopped) return;
    mHandlers.onState({LinkState::Connecting, "", mAttempt, 0, 0});
    mImpl->session = std::make_shared<Session>(*this, mImpl->ioc);
    mImpl->session->run();
}

void StreamConnection::onSessionEnded(Session* session, const std::string& why, int closeCode) {
    if (mImpl->session.get() != session) return;
    mImpl->session.reset();
    mOpen = false;
    if (mStopped) return;
    if (closeCode == int(websocket::close_code::policy_error) ||
        closeCode == int(websocket::close_code::too_big))
        return mHandlers.onState({LinkState::Refused, why, mAttempt, 0, closeCode});
    if (!mPolicy.reconnect)
        return mHandlers.onState({LinkState::Failed, why, mAttempt, 0, closeCode});
    scheduleRetry(why, closeCode);
}

void StreamConnection::scheduleRetry(const std::string& why, int closeCode) {
    // Jitter, so many clients of a restarted server do not all come back in step.
    std::uniform_real_distribution<double> jitter(0.8, 1.2);
    const double delay =
        std::min(kBackoffMaxMs, kBackoffFirstMs * std::pow(2.0, std::min(mAttempt, 16))) *
        jitter(mImpl->random);
    ++mAttempt;
    mHandlers.onState({LinkState::Retrying, why, mAttempt, delay, closeCode});
    mImpl->retryTimer.expires_after(std::chrono::milliseconds(std::int64_t(delay)));
    mImpl->retryTimer.async_wait([this](beast::error_code ec) {
        if (!ec) connect();
    });
}

void StreamConnection::post(std::string text) {
    net::post(mImpl->ioc, [this, text = std::move(text)]() mutable {
        if (mImpl->session) mImpl->session->write(std::move(text));
    });
}

bool StreamConnection::sendInput(nlohmann::json message, std::uint64_t* seq) {
    if (!mOpen || mStopped) return false;
    const std::uint64_t n = ++mSeq;
    message["seq"] = n;
    message["time"] = nowMs();
    if (seq) *seq = n;
    post(message.dump());
    return true;
}

void StreamConnection::sendInteraction(bool start) {
    if (!mOpen || mStopped) return;
    post(nlohmann::json{{"type", "interaction"}, {"state", start ? "start" : "end"}}.dump());
}

} // namespace svr::client
