// A tiny built-in bitmap font (5x7 glyphs of printable ASCII 32..126 in 6x8 cells) drawn into
// an RGBA Image8: chart labels of svr-loadtest, the status line of svr-client. No files, no
// font library; characters outside 32..126 draw as '?'.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "image/image.h"

namespace svr {

using Rgba8 = std::array<std::uint8_t, 4>;

// A glyph cell is kGlyphAdvance x kGlyphLineHeight pixels at scale 1 (the glyph and one
// pixel of spacing right and below).
constexpr int kGlyphWidth = 5, kGlyphHeight = 7, kGlyphAdvance = 6, kGlyphLineHeight = 8;

// Draws `text` with its top-left corner at (x, y), `scale` pixels per font pixel (>= 1),
// clipped to the image; '\n' starts a new line. Only the glyphs' pixels are written (no
// background); alpha < 255 blends over what is there. Returns the x after the last glyph.
int drawText(Image8& image, int x, int y, const std::string& text, Rgba8 colour, int scale = 1);

// The size in pixels `text` takes at `scale` (the widest line; lines times the line height).
int textWidth(const std::string& text, int scale = 1);
int textHeight(const std::string& text, int scale = 1);

// Fills a rectangle (clipped), blending by the colour's alpha; the charts' bars, axes and
// backgrounds.
void fillRect(Image8& image, int x, int y, int width, int height, Rgba8 colour);

// Column `c` of glyph `ch` (bit r set: row r from the top is on); for tests.
std::uint8_t glyphColumn(char ch, int c);

} // namespace svr
