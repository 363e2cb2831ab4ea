// The client's frame parser reads what the server's encoder writes, and rejects short,
// inconsistent and garbled messages with one line.
#include <gtest/gtest.h>

#include "client/core/stream_frame.h"
#include "core/error.h"
#include "net/stream_messages.h"

namespace svr::client {
namespace {

TEST(StreamFrame, ReadsTheServersFrames) {
    net::FrameHeader h;
    h.seq = 42;
    h.input = 17;
    h.clientTime = 5123.5;
    h.kind = net::StreamFrameKind::Final;
    h.final = true;
    h.width = 64;
    h.height = 48;
    h.format = "jpeg";
    h.renderMs = 3.25;
    const std::vector<std::uint8_t> image{0xFF, 0xD8, 1, 2, 3, 0xFF, 0xD9};
    const FrameMessage m = parseFrameMessage(net::encodeFrame(h, image));
    EXPECT_EQ(m.header["seq"].get<int>(), 42);
    EXPECT_EQ(m.header["input"].get<int>(), 17);
    EXPECT_DOUBLE_EQ(m.header["clientTime"].get<double>(), 5123.5);
    EXPECT_EQ(m.header["kind"], "final");
    EXPECT_TRUE(m.header["final"].get<bool>());
    EXPECT_DOUBLE_EQ(m.header["renderMs"].get<double>(), 3.25);
    EXPECT_EQ(m.image, std::string(image.begin(), image.end()));
}

std::string withPrefix(const std::string& header, std::size_t n) {
    std::string s{char(n >> 24), char(n >> 16), char(n >> 8), char(n)};
    return s + header;
}

TEST(StreamFrame, RejectsBadMessages) {
    EXPECT_THROW(parseFrameMessage(""), Error);
    EXPECT_THROW(parseFrameMessage(std::string("\0\0", 2)), Error);
    EXPECT_THROW(parseFrameMessage(withPrefix("{\"type\":\"frame\"}", 100)),
                 Error); // header past the end
    EXPECT_THROW(parseFrameMessage(withPrefix("{\"type\":\"frame\"", 15)), Error);  // not JSON
    EXPECT_THROW(parseFrameMessage(withPrefix("[1,2]", 5)), Error);                 // not an object
    EXPECT_THROW(parseFrameMessage(withPrefix("{\"type\":\"ready\"}", 16)), Error); // not a frame
    EXPECT_THROW(parseFrameMessage(withPrefix("x", 0xFFFFFFFFu)), Error);
    const FrameMessage m =
        parseFrameMessage(withPrefix("{\"type\":\"frame\"}", 16)); // no image: fine
    EXPECT_TRUE(m.image.empty());
    try {
        parseFrameMessage(withPrefix("{}", 9));
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("header of 9 bytes"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace svr::client
