#include "net/http_session.h"

#include <cstdio>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/bind_handler.hpp>
#include <boost/beast/core/string.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include "net/security.h"
#include "net/websocket_session.h"

namespace svr::net {

namespace beast = boost::beast;
namespace net = boost::asio;
namespace websocket = beast::websocket;

namespace {

constexpr std::size_t kMaxDrainBytes = 64u << 20;
constexpr std::chrono::seconds kDrainTimeout{2};

bool quiet(beast::error_code ec) {
    return ec == net::error::operation_aborted || ec == beast::error::timeout ||
           ec == http::error::end_of_stream || ec == net::error::connection_reset ||
           ec == net::error::eof || ec == net::error::broken_pipe;
}

void fail(beast::error_code ec, const char* what) {
    if (quiet(ec)) return;
    std::fprintf(stderr, "svr-server: http %s: %s\n", what, ec.message().c_str());
}

// The target without its query; a query may carry what should not be in a log.
std::string logPath(std::string_view target) {
    std::string p(target.substr(0, target.find('?')));
    if (p.size() > 200) p = p.substr(0, 200) + "...";
    for (char& c : p)
        if ((unsigned char)c < 0x20 || (unsigned char)c >= 0x7f) c = '?';
    return p;
}

} // namespace

HttpSession::HttpSession(net::ip::tcp::socket&& socket, ServerContext& context, HttpApi& api)
    : mStream(std::move(socket)), mContext(context), mApi(api) {
    ++mApi.connections;
    beast::error_code ec;
    const auto peer = mStream.socket().remote_endpoint(ec);
    if (!ec) mClient = peer.address().to_string();
}

HttpSession::~HttpSession() {
    if (mAnswering) --mApi.answering; // dropped mid-answer (the client went away)
    --mApi.connections;
}

void HttpSession::runBusy() {
    net::dispatch(mStream.get_executor(), [self = shared_from_this()] {
        self->mContext.metrics.error("connection_cap");
        self->mStart = std::chrono::steady_clock::now();
        self->refuse(http::status::service_unavailable,
                     "too many connections (" +
                         std::to_string(self->mContext.options.maxConnections) + "); retry later");
    });
}

void HttpSession::refuse(http::status status, const std::string& message) {
    Request blank;
    blank.version(11);
    blank.keep_alive(false);
    mMethod = "-";
    mPath = "-";
    mAnswering = true;
    ++mApi.answering;
    mDrainAfterWrite = true;
    answer(jsonError(blank, status, message));
}

void HttpSession::run() {
    // On the session's strand, which the listener gave the socket.
    net::dispatch(mStream.get_executor(),
                  beast::bind_front_handler(&HttpSession::doRead, shared_from_this()));
}

void HttpSession::doRead() {
    mParser.emplace();
    mParser->body_limit(mContext.options.maxHttpBody);
    mParser->header_limit(std::uint32_t(kMaxHeaderBytes));
    mStream.expires_after(kReadTimeout);
    http::async_read_header(mStream, mBuffer, *mParser,
                            beast::bind_front_handler(&HttpSession::onHeader, shared_from_this()));
}

void HttpSession::onHeader(beast::error_code ec, std::size_t bytes) {
    if (ec || mParser->is_done()) return onRead(ec, bytes);
    // A client that asks first (curl does for bodies over 1 KiB) waits for this before it
    // sends the body; the limits were checked on the header already.
    if (beast::iequals(mParser->get()[http::field::expect], "100-continue")) {
        mContinue = std::make_shared<http::response<http::empty_body>>(http::status::continue_,
                                                                       mParser->get().version());
        return http::async_write(mStream, *mContinue,
                                 [self = shared_from_this()](beast::error_code e, std::size_t) {
                                     self->mContinue.reset();
                                     if (e) return self->onRead(e, 0);
                                     self->readBody();
                                 });
    }
    readBody();
}

void HttpSession::readBody() {
    http::async_read(mStream, mBuffer, *mParser,
                     beast::bind_front_handler(&HttpSession::onRead, shared_from_this()));
}

void HttpSession::onRead(beast::error_code ec, std::size_t) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout) return doClose();
    mStart = std::chrono::steady_clock::now();
    if (ec == http::error::body_limit)
        return refuse(http::status::payload_too_large,
                      "request body over " + std::to_string(mContext.options.maxHttpBody) +
                          " bytes");
    if (ec == http::error::header_limit) {
        // The parser takes the request line first: without a target, the URL was too long.
        if (mParser->get().target().empty())
            return refuse(http::status::uri_too_long,
                          "URL over " + std::to_string(kMaxTargetBytes) + " bytes");
        return refuse(http::status::request_header_fields_too_large,
                      "request header over " + std::to_string(kMaxHeaderBytes) + " bytes");
    }
    if (ec) {
        // A malformed request (bad method, version, header, chunking): say so and close. A
        // client gone mid-request (partial_message) or a socket error gets no answer.
        if (ec.category() == beast::error_code(http::error::bad_method).category() &&
            ec != http::error::partial_message)
            return refuse(http::status::bad_request, "malformed HTTP request: " + ec.message());
        fail(ec, "read");
        return doClose();
    }
    Request& request = mParser->get();
    mMethod = std::string(request.method_string());
    mPath = logPath(request.target());
    mAnswering = true;
    ++mApi.answering;
    if (request.target().size() > kMaxTargetBytes) {
        mDrainAfterWrite = false;
        Response res = jsonError(request, http::status::uri_too_long,
                                 "URL over " + std::to_string(kMaxTargetBytes) + " bytes");
        res.keep_alive(false);
        return answer(std::move(res));
    }
    if (request.target().substr(0, 7) == "/api/v1") {
        const std::string client = clientAddress(mClient, request["X-Forwarded-For"],
                                                 mContext.options.trustedProxies);
        if (const int wait = mContext.rateLimiter.take(client)) {
            mContext.metrics.error("rate_limit");
            Response res = jsonError(request, http::status::too_many_requests,
                                     "more than " + std::to_string(int(mContext.options.rateLimit)) +
                                         " requests per second from " + client +
                                         "; retry in " + std::to_string(wait) + " s");
            res.set(http::field::retry_after, std::to_string(wait));
            return answer(std::move(res));
        }
    }
    if (websocket::is_upgrade(request)) return upgrade();
    // The answer may come from a render worker: back to this session's strand to write it.
    mApi.handle(mParser->release(), [self = shared_from_this()](Response res) {
        net::post(self->mStream.get_executor(),
                  [self, res = std::move(res)]() mutable { self->answer(std::move(res)); });
    });
}

void HttpSession::upgrade() {
    Request& request = mParser->get();
    const std::string_view path = request.target().substr(0, request.target().find('?'));
    if (path != "/api/v1/stream")
        return answer(jsonError(request, http::status::not_found, "no WebSocket endpoint here"));
    if (mApi.stopping())
        return answer(
            jsonError(request, http::status::service_unavailable, "the server is shutting down"));
    if (!originAllowed(request[http::field::origin], request[http::field::host],
                       mContext.options.allowedOrigins)) {
        mContext.metrics.error("origin");
        return answer(jsonError(request, http::status::forbidden, "origin not allowed"));
    }
    if (!mContext.reserveStreamSession()) {
        mContext.metrics.error("session_cap");
        return answer(jsonError(request, http::status::service_unavailable,
                                "too many stream sessions (" +
                                    std::to_string(mContext.options.maxSessions) +
                                    "); retry later"));
    }
    mContext.metrics.httpRequest(101);
    finishAnswer(101);
    mStream.expires_never(); // the WebSocket keeps its own timeouts
    runWebsocketSession(std::move(mStream), mContext, mParser->release());
}

void HttpSession::answer(Response response) {
    if (mApi.stopping()) response.keep_alive(false);
    // Counted now, not when the write completes: the client may ask /metrics before that.
    mContext.metrics.httpRequest(int(response.result_int()));
    mResponse = std::make_shared<Response>(std::move(response));
    mStream.expires_after(mContext.options.writeTimeout);
    http::async_write(mStream, *mResponse,
                      beast::bind_front_handler(&HttpSession::onWrite, shared_from_this(),
                                                mResponse->need_eof()));
}

void HttpSession::finishAnswer(int status) {
    if (!mAnswering) return;
    mAnswering = false;
    --mApi.answering;
    const double ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - mStart)
            .count();
    std::fprintf(stderr, "%s %s %d %.1f ms\n", mMethod.c_str(), mPath.c_str(), status, ms);
}

void HttpSession::onWrite(bool close, beast::error_code ec, std::size_t) {
    const int status = mResponse ? int(mResponse->result_int()) : 0;
    mResponse.reset();
    finishAnswer(status);
    if (ec) {
        fail(ec, "write");
        return doClose();
    }
    if (mDrainAfterWrite) return doDrain();
    if (close) return doClose();
    doRead();
}

void HttpSession::doDrain() {
    beast::error_code ec;
    mStream.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    mBuffer.consume(mBuffer.size());
    mStream.expires_after(kDrainTimeout);
    mStream.async_read_some(net::buffer(mDrainBuffer),
                            beast::bind_front_handler(&HttpSession::onDrain, shared_from_this()));
}

void HttpSession::onDrain(beast::error_code ec, std::size_t bytes) {
    mDrained += bytes;
    if (ec || mDrained > kMaxDrainBytes) return doClose();
    mStream.async_read_some(net::buffer(mDrainBuffer),
                            beast::bind_front_handler(&HttpSession::onDrain, shared_from_this()));
}

void HttpSession::doClose() {
    beast::error_code ec;
    mStream.socket().shutdown(net::ip::tcp::socket::shutdown_send, ec);
    mStream.socket().close(ec);
}

} // namespace svr::net
