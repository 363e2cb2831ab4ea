// The stream's messages without a server: strict parsing, settings bounds, the frame format.
#include <gtest/gtest.h>

#include "core/error.h"
#include "net/stream_messages.h"

namespace svr::net {
namespace {

TEST(StreamMessages, ShorthandsBecomeViewMessages) {
    ClientMessage m = parseClientMessage(R"({"type": "viewport", "seq": 7, "time": 12.5, "width": 640, "height": 480})");
    EXPECT_EQ(m.type, MessageType::View);
    EXPECT_EQ(*m.seq, 7u);
    EXPECT_EQ(*m.clientTime, 12.5);
    EXPECT_EQ((*m.view)["size"], nlohmann::json::array({640, 480}));
    m = parseClientMessage(R"({"type": "method", "method": "nearest"})");
    EXPECT_EQ((*m.view)["method"], "nearest");
    m = parseClientMessage(R"({"type": "interaction", "state": "end"})");
    EXPECT_TRUE(m.interactionEnd);
}

TEST(StreamMessages, BadMessagesAreErrors) {
    for (const char* text : {"", "nul", "{", "[]", "42", R"({"seq": 1})", R"({"type": 3})", R"({"type": "hello"})",
                             R"({"type": "hello", "dataset": 5})", R"({"type": "view"})", R"({"type": "view", "view": 3})",
                             R"({"type": "camera", "camera": {}, "extra": 1})", R"({"type": "viewport", "width": 0, "height": 5})",
                             R"({"type": "viewport", "width": 5.5, "height": 5})", R"({"type": "camera", "seq": -1, "camera": {}})",
                             R"({"type": "camera", "seq": 18446744073709551615, "camera": {}})",
                             R"({"type": "interaction", "state": "sideways"})", R"({"type": "settings", "settings": []})"}) {
        EXPECT_THROW(parseClientMessage(text), Error) << text;
    }
}

TEST(StreamMessages, SettingsStayWithinTheirBounds) {
    StreamSettings s = applySettings({{"tauMin", 2}, {"tauMax", 16}, {"tauInteractive", 100}, {"stillFormat", "png"}}, {});
    EXPECT_EQ(s.tauInteractive, 16.f); // clamped into [tauMin, tauMax]
    EXPECT_TRUE(s.stillPng);
    for (nlohmann::json bad : {nlohmann::json{{"qualityStill", 0}}, nlohmann::json{{"qualityStill", 101}},
                               nlohmann::json{{"resolutionScale", 0.01}}, nlohmann::json{{"tauMin", 9}, {"tauMax", 3}},
                               nlohmann::json{{"frameBudgetMs", -1}}, nlohmann::json{{"stillFormat", "gif"}},
                               nlohmann::json{{"adaptive", 1}}, nlohmann::json{{"unknown", 1}}})
        EXPECT_THROW(applySettings(bad, {}), Error) << bad.dump();
}

TEST(StreamMessages, AFrameIsItsLengthPrefixedHeaderThenTheImage) {
    FrameHeader h;
    h.seq = 3;
    h.input = 9;
    h.final = true;
    h.kind = StreamFrameKind::Final;
    h.problem = std::string("bad \xff byte"); // not UTF-8: replaced, not thrown
    std::vector<std::uint8_t> image = {0xFF, 0xD8, 1, 2, 3};
    std::string frame = encodeFrame(h, image);
    const std::size_t n = (std::size_t(std::uint8_t(frame[0])) << 24) | (std::size_t(std::uint8_t(frame[1])) << 16) |
                          (std::size_t(std::uint8_t(frame[2])) << 8) | std::size_t(std::uint8_t(frame[3]));
    nlohmann::json header = nlohmann::json::parse(frame.substr(4, n));
    EXPECT_EQ(header["seq"], 3);
    EXPECT_EQ(header["input"], 9);
    EXPECT_EQ(header["kind"], "final");
    EXPECT_EQ(frame.substr(4 + n), std::string(image.begin(), image.end()));
}

} // namespace
} // namespace svr::net
