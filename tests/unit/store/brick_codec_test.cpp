// The brick record on its own: every encoding round-trips, uniform bricks shrink to a header,
// and any damaged byte is either harmless or a FormatError, never a wrong brick.
#include <gtest/gtest.h>

#include "store/brick_codec.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

using store::BrickEncoding;
using store::FormatError;

BrickEncoding encodingOf(const store::EncodedBrick& e) { return BrickEncoding(e.record[1]); }

TEST(BrickCodec, EveryMethodAndStyleRoundTrips) {
    std::mt19937 rng(7);
    for (int m = 0; m < kMethodCount; ++m)
        for (int bits : {8, 16})
            for (auto style : {BrickStyle::Random, BrickStyle::Smooth, BrickStyle::Uniform,
                               BrickStyle::UniformUnflagged, BrickStyle::Narrow})
                for (int edge : {1, 5, 8}) {
                    BrickKey key{Method(m), 1, 3, 0, 2};
                    Brick b = makeBrick(key, edge, bits, style, rng);
                    store::EncodedBrick e = store::encodeBrick(b);
                    Brick d = store::decodeBrick(e.record.data(), e.record.size(), key);
                    EXPECT_TRUE(sameBrick(b, d)) << m << " " << bits << " " << int(style);
                    NodeInfo want = expectedNode(b);
                    EXPECT_EQ(e.node.flags, want.flags);
                    EXPECT_EQ(e.node.minValue, want.minValue);
                    EXPECT_EQ(e.node.maxValue, want.maxValue);
                    EXPECT_EQ(e.node.splitPercent, want.splitPercent);
                    EXPECT_EQ(d.minValue, want.minValue);
                    EXPECT_EQ(d.maxValue, want.maxValue);
                }
}

TEST(BrickCodec, UniformBricksAreHeaderOnly) {
    std::mt19937 rng(1);
    for (auto style : {BrickStyle::Uniform, BrickStyle::UniformUnflagged}) {
        Brick b = makeBrick({Method::Linear, 2, 0, 0, 0}, 32, 16, style, rng);
        store::EncodedBrick e = store::encodeBrick(b);
        EXPECT_EQ(e.record.size(), store::kBrickHeaderSize);
        EXPECT_EQ(encodingOf(e), BrickEncoding::Uniform);
        Brick d = store::decodeBrick(e.record.data(), e.record.size(), b.key);
        EXPECT_TRUE(d.uniform);
        EXPECT_TRUE(d.values.empty());
    }
}

TEST(BrickCodec, NarrowSixteenBitBricksUseEightBitDeltas) {
    std::mt19937 rng(2);
    Brick values = makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 16, BrickStyle::Narrow, rng);
    EXPECT_EQ(encodingOf(store::encodeBrick(values)), BrickEncoding::Values8);
    Brick wide = makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 16, BrickStyle::Random, rng);
    EXPECT_EQ(encodingOf(store::encodeBrick(wide)), BrickEncoding::Values16);
    Brick split = makeBrick({Method::Split, 1, 0, 0, 0}, 8, 8, BrickStyle::Random, rng);
    EXPECT_EQ(encodingOf(store::encodeBrick(split)), BrickEncoding::Split8);
    Brick split16 = makeBrick({Method::Split, 1, 0, 0, 0}, 8, 16, BrickStyle::Random, rng);
    EXPECT_EQ(encodingOf(store::encodeBrick(split16)), BrickEncoding::Split16);
}

TEST(BrickCodec, MalformedBricksAreRejected) {
    std::mt19937 rng(3);
    Brick split0 = makeBrick({Method::Split, 1, 0, 0, 0}, 4, 8, BrickStyle::Random, rng);
    split0.key.level = 0;
    EXPECT_THROW(store::encodeBrick(split0), Error);
    Brick apron = makeBrick({Method::Linear, 1, 0, 0, 0}, 4, 8, BrickStyle::Random, rng);
    apron.apron = 0;
    EXPECT_THROW(store::encodeBrick(apron), Error);
    Brick shortValues = makeBrick({Method::Nearest, 1, 0, 0, 0}, 4, 8, BrickStyle::Random, rng);
    shortValues.values.pop_back();
    EXPECT_THROW(store::encodeBrick(shortValues), Error);
    Brick mixed = makeBrick({Method::Nearest, 1, 0, 0, 0}, 4, 8, BrickStyle::Random, rng);
    mixed.split.resize(mixed.voxelCount());
    EXPECT_THROW(store::encodeBrick(mixed), Error);
}

TEST(BrickCodec, RecordUnderAnotherKeyIsRejected) {
    std::mt19937 rng(4);
    Brick b = makeBrick({Method::Nearest, 1, 1, 2, 3}, 4, 8, BrickStyle::Random, rng);
    store::EncodedBrick e = store::encodeBrick(b);
    EXPECT_THROW(store::decodeBrick(e.record.data(), e.record.size(), {Method::Nearest, 1, 1, 2, 4}),
                 FormatError);
}

// Every byte of a record damaged in every bit: the decoder throws or returns the original brick.
TEST(BrickCodec, EveryBitFlipIsDetected) {
    std::mt19937 rng(5);
    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
        Brick b = makeBrick({m, 1, 0, 1, 0}, 4, 16, BrickStyle::Smooth, rng);
        store::EncodedBrick e = store::encodeBrick(b);
        int undetected = 0;
        for (std::size_t i = 0; i < e.record.size(); ++i)
            for (int bit = 0; bit < 8; ++bit) {
                store::Bytes damaged = e.record;
                damaged[i] = std::uint8_t(damaged[i] ^ (1u << bit));
                try {
                    Brick d = store::decodeBrick(damaged.data(), damaged.size(), b.key);
                    ASSERT_TRUE(sameBrick(b, d)) << "byte " << i << " bit " << bit;
                    ++undetected;
                } catch (const FormatError&) {
                }
            }
        // LZO ignores a few bits of its stream; such a flip must decode to the same brick
        // (asserted above), and the payload CRC catches every flip that changes the voxels.
        EXPECT_LT(undetected, 16);
        for (std::size_t cut = 0; cut < e.record.size(); ++cut)
            EXPECT_THROW(store::decodeBrick(e.record.data(), cut, b.key), FormatError);
    }
}

TEST(BrickCodec, SplitLevelZeroFromNearest) {
    std::mt19937 rng(6);
    Brick n = makeBrick({Method::Nearest, 0, 1, 1, 0}, 4, 8, BrickStyle::Random, rng);
    Brick s = store::splitFromNearest(n);
    EXPECT_EQ(s.key.method, Method::Split);
    ASSERT_EQ(s.split.size(), n.values.size());
    for (std::size_t i = 0; i < n.values.size(); ++i) {
        EXPECT_EQ(s.split[i].front, n.values[i]);
        EXPECT_EQ(s.split[i].back, n.values[i]);
        EXPECT_EQ(s.split[i].plane, 0u);
    }
}

} // namespace
} // namespace svr::test
