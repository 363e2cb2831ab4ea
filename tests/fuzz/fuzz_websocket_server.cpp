// libFuzzer: the WebSocket accept-and-read path, as Boost.Beast's own
// test/fuzz/websocket_server.cpp does it: the input is what a client sends (an upgrade request,
// then frames) on an in-memory stream; the server side accepts with the server's options
// (no permessage-deflate, the message limit) and reads messages until the input ends, and
// every text message goes through the stream's control-message parser as the session would.
#include <cstddef>
#include <cstdint>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/beast/_experimental/test/stream.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/websocket.hpp>

#include "core/error.h"
#include "net/stream_messages.h"

namespace beast = boost::beast;
namespace websocket = beast::websocket;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    boost::asio::io_context ioc;
    beast::test::stream remote(ioc);
    websocket::stream<beast::test::stream> ws(ioc);
    ws.next_layer().connect(remote);
    remote.write_some(boost::asio::buffer(data, size));
    remote.close();
    ws.read_message_max(1 << 20);
    websocket::permessage_deflate pmd;
    pmd.server_enable = false;
    ws.set_option(pmd);
    beast::error_code ec;
    ws.accept(ec);
    if (ec) return 0;
    beast::flat_buffer buffer;
    for (int messages = 0; messages < 64; ++messages) {
        ws.read(buffer, ec);
        if (ec) break;
        if (ws.got_text()) {
            try {
                svr::net::parseClientMessage(beast::buffers_to_string(buffer.data()));
            } catch (const svr::Error&) {
            }
        }
        buffer.consume(buffer.size());
    }
    return 0;
}
