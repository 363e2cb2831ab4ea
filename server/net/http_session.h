// One HTTP connection, as in Beast's advanced server: reads a request under the limits (body,
// header, URL, time), answers it through HttpApi, one response at a time, keeps the connection
// alive when asked, and hands an accepted WebSocket upgrade of /api/v1/stream over to
// runWebsocketSession (after the Origin and the session cap are checked).
#pragma once

#include <array>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/empty_body.hpp>
#include <boost/beast/http/parser.hpp>

#include "net/http_api.h"

namespace svr::net {

class HttpSession : public std::enable_shared_from_this<HttpSession> {
public:
    // Limits that are not options (SPEC §11).
    static constexpr std::size_t kMaxHeaderBytes = 16 * 1024; // 431 beyond
    static constexpr std::size_t kMaxTargetBytes = 8 * 1024;  // 414 beyond
    static constexpr std::chrono::seconds kReadTimeout{30};   // a whole request, or idle keep-alive

    HttpSession(boost::asio::ip::tcp::socket&& socket, ServerContext& context, HttpApi& api);
    ~HttpSession();

    void run(); // starts reading on the session's strand
    // Over --max-connections: answers 503 without reading a request, then closes.
    void runBusy();

private:
    void doRead();
    void onHeader(boost::beast::error_code ec, std::size_t bytes);
    void readBody();
    void onRead(boost::beast::error_code ec, std::size_t bytes);
    void upgrade();
    // An answer without a request to go with it (a limit, a malformed request): then close.
    void refuse(boost::beast::http::status status, const std::string& message);
    void answer(Response response); // on the strand
    void onWrite(bool close, boost::beast::error_code ec, std::size_t bytes);
    // After an error answer with the request unread: stop sending, read and drop what the
    // client still sends for a moment, then close, so the client sees the answer and not a reset.
    void doDrain();
    void onDrain(boost::beast::error_code ec, std::size_t bytes);
    void doClose();
    void finishAnswer(int status);

    boost::beast::tcp_stream mStream;
    boost::beast::flat_buffer mBuffer;
    std::optional<boost::beast::http::request_parser<boost::beast::http::string_body>> mParser;
    ServerContext& mContext;
    HttpApi& mApi;
    std::string mClient; // the peer's address, the rate limit's key
    std::shared_ptr<Response> mResponse; // the one being written
    std::shared_ptr<boost::beast::http::response<boost::beast::http::empty_body>> mContinue;
    bool mAnswering = false; // counted in mApi.answering
    bool mDrainAfterWrite = false;
    std::size_t mDrained = 0;
    std::array<char, 16 * 1024> mDrainBuffer{};
    // For the access log: never the query string, never a header (the token is in one).
    std::string mMethod, mPath;
    std::chrono::steady_clock::time_point mStart;
};

} // namespace svr::net
