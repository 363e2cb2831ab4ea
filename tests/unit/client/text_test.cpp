// The bitmap font: every printable glyph has pixels and differs from the others, text lands
// where asked at the asked scale, clipped to the image.
#include <gtest/gtest.h>

#include <set>
#include <vector>

#include "image/text.h"

namespace svr {
namespace {

int litPixels(const Image8& image) {
    int n = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4)
        n += image.rgba[i] != 0;
    return n;
}

Image8 blank(int w, int h) {
    Image8 image;
    image.width = w;
    image.height = h;
    image.rgba.assign(std::size_t(w) * std::size_t(h) * 4, 0);
    return image;
}

TEST(Text, EveryPrintableGlyphIsDrawnAndDistinct) {
    std::set<std::vector<std::uint8_t>> seen;
    for (char ch = 33; ch < 127; ++ch) {
        std::vector<std::uint8_t> columns;
        int bits = 0;
        for (int c = 0; c < kGlyphWidth; ++c) {
            columns.push_back(glyphColumn(ch, c));
            EXPECT_LT(glyphColumn(ch, c), 0x80) << ch; // 7 rows
            bits += __builtin_popcount(glyphColumn(ch, c));
        }
        EXPECT_GT(bits, 0) << "glyph '" << ch << "' is empty";
        EXPECT_TRUE(seen.insert(columns).second) << "glyph '" << ch << "' repeats another";
    }
    for (int c = 0; c < kGlyphWidth; ++c)
        EXPECT_EQ(glyphColumn(' ', c), 0);
    // Outside 32..126: the question mark.
    for (int c = 0; c < kGlyphWidth; ++c)
        EXPECT_EQ(glyphColumn('\x01', c), glyphColumn('?', c));
}

TEST(Text, DrawsAtPositionScaleAndColour) {
    Image8 image = blank(64, 32);
    int bits = 0;
    for (int c = 0; c < kGlyphWidth; ++c)
        bits += __builtin_popcount(glyphColumn('H', c));
    const int end = drawText(image, 3, 4, "H", {200, 10, 20, 255}, 2);
    EXPECT_EQ(end, 3 + kGlyphAdvance * 2);
    EXPECT_EQ(litPixels(image), bits * 4);
    // 'H' is lit in its first column from the top row down.
    const std::uint8_t* p = &image.rgba[(std::size_t(4) * 64 + 3) * 4];
    EXPECT_EQ(p[0], 200);
    EXPECT_EQ(p[1], 10);
    EXPECT_EQ(p[3], 255);
    EXPECT_EQ(image.rgba[(std::size_t(4) * 64 + 2) * 4], 0); // left of it: untouched
    EXPECT_EQ(textWidth("ab\nabcd", 1), 4 * kGlyphAdvance);
    EXPECT_EQ(textHeight("ab\nabcd", 3), 2 * kGlyphLineHeight * 3);
}

TEST(Text, ClipsAndBlends) {
    Image8 image = blank(10, 10);
    drawText(image, -20, -3, "Wide text far off the image", {255, 255, 255, 255}, 3);
    drawText(image, 8, 8, "#", {255, 255, 255, 255}, 4);
    fillRect(image, -5, -5, 100, 100, {255, 0, 0, 128});
    fillRect(image, 0, 0, 0, 5, {0, 255, 0, 255}); // empty: nothing
    const std::uint8_t* p = &image.rgba[0];
    EXPECT_NEAR(p[0], 128, 1);
    EXPECT_EQ(p[1], 0);
}

} // namespace
} // namespace svr
