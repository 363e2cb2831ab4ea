// Test fixture: a WebSocket client of the stream (Beast), every read and write bounded in time
// (async operations run for at most the given time), with the frame format of
// docs/PROTOCOL.md decoded by the clients' parser (client/core/stream_frame.h).
#pragma once

#include <chrono>
#include <deque>
#include <optional>
#include <stdexcept>
#include <string>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include "client/core/stream_frame.h"

namespace svr::test {

// No message came in the time given (the connection is still there).
struct StreamTimeout : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct StreamMessage {
    std::string error;           // the read failed (read() throws it)
    bool binary = false;
    nlohmann::json json;         // a text message, or a frame's header
    std::string image;           // a frame's JPEG or PNG bytes
    bool closed = false;         // the server closed: closeCode says how
    int closeCode = 0;
};

class StreamClient {
public:
    // receiveBuffer > 0: the socket's receive buffer, set before connecting (a slow reader).
    explicit StreamClient(int port, int receiveBuffer = 0) : mWs(mIo) {
        namespace beast = boost::beast;
        const boost::asio::ip::tcp::endpoint server(boost::asio::ip::make_address("127.0.0.1"), (unsigned short)port);
        auto& socket = beast::get_lowest_layer(mWs).socket();
        socket.open(boost::asio::ip::tcp::v4());
        if (receiveBuffer > 0) socket.set_option(boost::asio::socket_base::receive_buffer_size(receiveBuffer));
        socket.connect(server);
        mWs.read_message_max(64 << 20);
        mWs.handshake("127.0.0.1:" + std::to_string(port), "/api/v1/stream");
    }

    void send(const nlohmann::json& j) { sendText(j.dump()); }
    void sendText(const std::string& text) {
        namespace beast = boost::beast;
        mWs.text(true);
        bool done = false;
        beast::error_code result;
        mWs.async_write(boost::asio::buffer(text), [&](beast::error_code ec, std::size_t) {
            result = ec;
            done = true;
        });
        const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
        while (!done && std::chrono::steady_clock::now() < deadline) {
            if (mIo.stopped()) mIo.restart();
            mIo.run_one_for(std::chrono::milliseconds(100));
        }
        if (!done) throw std::runtime_error("the server took no message for 20 s");
        if (result) throw std::runtime_error("stream write failed: " + result.message());
    }

    // The next message within `timeout`; StreamTimeout when none comes (the read stays
    // outstanding, so a later call picks the message up: a cancelled Beast read would leave the
    // stream failed).
    StreamMessage read(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
        if (!mReading && mInbox.empty()) startRead();
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        while (mInbox.empty()) {
            auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) throw StreamTimeout("no message from the server in time");
            if (mIo.stopped()) mIo.restart();
            mIo.run_one_for(left);
        }
        StreamMessage m = std::move(mInbox.front());
        mInbox.pop_front();
        if (!m.error.empty()) throw std::runtime_error(m.error);
        return m;
    }

    // Reads until a frame marked final (returned); text messages and other frames go to `seen`.
    StreamMessage readUntilFinal(std::vector<StreamMessage>* seen = nullptr,
                                 std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
        const auto deadline = std::chrono::steady_clock::now() + timeout;
        for (;;) {
            auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
            if (left.count() <= 0) throw std::runtime_error("no final frame in time");
            StreamMessage m = read(left);
            if (m.closed) throw std::runtime_error("the server closed the stream (" + std::to_string(m.closeCode) + ")");
            if (m.binary && m.json.value("final", false)) return m;
            if (seen) seen->push_back(std::move(m));
        }
    }

    boost::asio::ip::tcp::socket& socket() { return boost::beast::get_lowest_layer(mWs).socket(); }

private:
    void startRead() {
        namespace beast = boost::beast;
        mReading = true;
        mWs.async_read(mBuffer, [this](beast::error_code ec, std::size_t) {
            mReading = false;
            mInbox.push_back(decode(ec));
            mBuffer.consume(mBuffer.size());
            if (!ec) startRead();
        });
    }

    StreamMessage decode(boost::beast::error_code result) {
        namespace beast = boost::beast;
        StreamMessage m;
        // A close frame was received even when answering it failed (the server may have cut the
        // connection after sending it).
        if (result == beast::websocket::error::closed || (result && mWs.reason().code != beast::websocket::close_code::none)) {
            m.closed = true;
            m.closeCode = int(mWs.reason().code);
            return m;
        }
        if (result) {
            m.error = "stream read failed: " + result.message();
            return m;
        }
        std::string data = beast::buffers_to_string(mBuffer.data());
        m.binary = mWs.got_binary();
        try {
            if (!m.binary) {
                m.json = nlohmann::json::parse(data);
                return m;
            }
            client::FrameMessage frame = client::parseFrameMessage(data);
            m.json = std::move(frame.header);
            m.image = std::move(frame.image);
        } catch (const std::exception& e) {
            m.error = e.what();
        }
        return m;
    }

    boost::beast::flat_buffer mBuffer;
    std::deque<StreamMessage> mInbox;
    bool mReading = false;
    boost::asio::io_context mIo;
    boost::beast::websocket::stream<boost::beast::tcp_stream> mWs;
};

} // namespace svr::test
