#include "net/listener.h"

#include <cstdio>

#include <boost/asio/dispatch.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/bind_handler.hpp>

#include "core/error.h"
#include "net/http_session.h"

namespace svr::net {

namespace beast = boost::beast;
namespace net = boost::asio;
using tcp = net::ip::tcp;

Listener::Listener(net::io_context& ioc, const tcp::endpoint& endpoint, ServerContext& context,
                   HttpApi& api)
    : mIoc(ioc), mAcceptor(net::make_strand(ioc)), mRetry(mAcceptor.get_executor()),
      mContext(context), mApi(api) {
    beast::error_code ec;
    auto check = [&](const char* what) {
        if (ec)
            throw Error("cannot listen on " + endpoint.address().to_string() + ":" +
                        std::to_string(endpoint.port()) + ": " + what + ": " + ec.message());
    };
    mAcceptor.open(endpoint.protocol(), ec);
    check("open");
    mAcceptor.set_option(net::socket_base::reuse_address(true), ec);
    check("set_option");
    mAcceptor.bind(endpoint, ec);
    check("bind");
    mAcceptor.listen(net::socket_base::max_listen_connections, ec);
    check("listen");
}

void Listener::run() {
    net::dispatch(mAcceptor.get_executor(),
                  beast::bind_front_handler(&Listener::doAccept, shared_from_this()));
}

void Listener::stop() {
    net::post(mAcceptor.get_executor(), [self = shared_from_this()] {
        beast::error_code ec;
        self->mAcceptor.close(ec);
        self->mRetry.cancel();
    });
}

void Listener::doAccept() {
    if (!mAcceptor.is_open()) return;
    // Each connection on a strand of its own: its handlers never run at once.
    mAcceptor.async_accept(net::make_strand(mIoc),
                           beast::bind_front_handler(&Listener::onAccept, shared_from_this()));
}

void Listener::onAccept(beast::error_code ec, tcp::socket socket) {
    if (ec == net::error::operation_aborted || !mAcceptor.is_open()) return;
    if (ec) {
        std::fprintf(stderr, "svr-server: accept: %s\n", ec.message().c_str());
        // Wait a moment: an error like EMFILE would otherwise repeat at once, forever.
        mRetry.expires_after(std::chrono::milliseconds(100));
        mRetry.async_wait([self = shared_from_this()](beast::error_code) { self->doAccept(); });
        return;
    }
    auto session = std::make_shared<HttpSession>(std::move(socket), mContext, mApi);
    // Each connection costs a socket and buffers: past the cap, a 503 instead of a session.
    if (mApi.connections.load() > mContext.options.maxConnections)
        session->runBusy();
    else
        session->run();
    doAccept();
}

} // namespace svr::net
