// The decoder thread: JPEG and PNG frames to RGBA, the newest frame wins, bad images are
// counted and skipped.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "client/viewer/frame_decoder.h"

namespace svr::client {
namespace {

using namespace std::chrono_literals;

FrameMessage frame(int seq, const std::string& format, int width, int height) {
    std::vector<std::uint8_t> rgba(std::size_t(width) * std::size_t(height) * 4);
    for (std::size_t i = 0; i < rgba.size(); i += 4) {
        rgba[i] = std::uint8_t(seq * 40);
        rgba[i + 1] = 128;
        rgba[i + 2] = 30;
        rgba[i + 3] = 255;
    }
    const auto bytes = format == "png" ? encodePng(rgba.data(), width, height)
                                       : encodeJpeg(rgba.data(), width, height, 95);
    FrameMessage m;
    m.header = {{"type", "frame"}, {"seq", seq}, {"format", format}, {"final", format == "png"}};
    m.image.assign(bytes.begin(), bytes.end());
    return m;
}

std::optional<DecodedFrame> waitFor(FrameDecoder& d, std::atomic<int>& decoded, int count) {
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (decoded < count && std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(1ms);
    return d.take();
}

TEST(FrameDecoder, DecodesJpegAndPngFrames) {
    std::atomic<int> decoded{0};
    FrameDecoder d([&] { ++decoded; });
    d.submit({frame(1, "jpeg", 64, 48), 5.0, 100});
    auto f = waitFor(d, decoded, 1);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->image.width, 64);
    EXPECT_EQ(f->image.height, 48);
    EXPECT_NEAR(f->image.rgba[0], 40, 3);
    EXPECT_NEAR(f->image.rgba[1], 128, 3);
    EXPECT_EQ(f->header["seq"], 1);
    EXPECT_EQ(f->receivedMs, 5.0);
    d.submit({frame(2, "png", 16, 8), 6.0, 100});
    f = waitFor(d, decoded, 2);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->image.rgba[0], 80); // lossless
    EXPECT_FALSE(d.take()) << "each frame is taken once";
}

TEST(FrameDecoder, TheNewestFrameWins) {
    std::atomic<int> decoded{0};
    FrameDecoder d([&] { ++decoded; });
    for (int seq = 1; seq <= 40; ++seq)
        d.submit({frame(seq % 6, "jpeg", 256, 256), double(seq), 100});
    d.submit({frame(5, "png", 8, 8), 99.0, 100});
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    std::optional<DecodedFrame> last;
    std::uint64_t taken = 0;
    while (std::chrono::steady_clock::now() < deadline) {
        if (auto f = d.take()) {
            last = std::move(f);
            ++taken;
        }
        if (last && last->receivedMs == 99.0) break;
        std::this_thread::sleep_for(1ms);
    }
    ASSERT_TRUE(last);
    EXPECT_EQ(last->receivedMs, 99.0);
    EXPECT_LT(decoded.load(), 41) << "frames waiting behind newer ones were never decoded";
    // Every frame was shown or replaced by a newer one, waiting to be decoded or to be taken.
    EXPECT_EQ(taken + d.dropped(), 41u);
}

TEST(FrameDecoder, ADamagedImageIsCountedAndSkipped) {
    std::atomic<int> decoded{0};
    FrameDecoder d([&] { ++decoded; });
    FrameMessage bad = frame(1, "jpeg", 8, 8);
    bad.image = "not a jpeg at all";
    d.submit({bad, 1.0, 10});
    d.submit({frame(2, "jpeg", 8, 8), 2.0, 10});
    auto f = waitFor(d, decoded, 1);
    const auto deadline = std::chrono::steady_clock::now() + 10s;
    while (d.failed() + std::uint64_t(decoded) + d.dropped() < 2 &&
           std::chrono::steady_clock::now() < deadline)
        std::this_thread::sleep_for(1ms);
    ASSERT_TRUE(f);
    EXPECT_EQ(f->receivedMs, 2.0);
    if (d.failed() == 1) {
        EXPECT_NE(d.lastError().find("frame 1"), std::string::npos) << d.lastError();
    }
}

} // namespace
} // namespace svr::client
