// Accepts TCP connections and starts an HttpSession on a strand of its own for each, as in
// Beast's advanced server. stop() closes the acceptor (the first step of a graceful shutdown).
#pragma once

#include <memory>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/error.hpp>

#include "net/http_api.h"

namespace svr::net {

class Listener : public std::enable_shared_from_this<Listener> {
public:
    // Binds and listens (port 0: any free port); svr::Error naming the address on failure.
    Listener(boost::asio::io_context& ioc, const boost::asio::ip::tcp::endpoint& endpoint,
             ServerContext& context, HttpApi& api);

    boost::asio::ip::tcp::endpoint localEndpoint() const { return mAcceptor.local_endpoint(); }
    void run();
    void stop(); // thread-safe

private:
    void doAccept();
    void onAccept(boost::beast::error_code ec, boost::asio::ip::tcp::socket socket);

    boost::asio::io_context& mIoc;
    boost::asio::ip::tcp::acceptor mAcceptor;
    boost::asio::steady_timer mRetry; // after an accept error (e.g. out of descriptors)
    ServerContext& mContext;
    HttpApi& mApi;
};

} // namespace svr::net
