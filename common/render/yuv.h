// RGBA to YCbCr 4:2:0, as JFIF defines it (full-range BT.601) and libjpeg-turbo's
// tjCompressFromYUVPlanes takes it. One SVR_HOSTDEV function per 2x2 block, so the CPU backend
// (per tile) and the CUDA backend (a kernel) write the same bytes. Integer arithmetic with
// libjpeg's 16-bit fixed-point coefficients; a chroma sample is taken from the sum of its 2x2
// pixels, and pixels past an odd edge repeat the edge (as libjpeg pads).
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/hostdev.h"

namespace svr {

struct YuvPlanes {
    std::uint8_t* y = nullptr;  // width x height
    std::uint8_t* cb = nullptr; // ceil(width/2) x ceil(height/2)
    std::uint8_t* cr = nullptr;
    int width = 0, height = 0;
};

// The 2x2 block whose top-left pixel is (2*bx, 2*by).
SVR_HOSTDEV inline void rgbaBlockToYuv420(const std::uint8_t* rgba, const YuvPlanes& out, int bx,
                                          int by) {
    const int x0 = 2 * bx, y0 = 2 * by;
    int rs = 0, gs = 0, bs = 0;
    for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
            const int x = x0 + dx < out.width ? x0 + dx : out.width - 1;
            const int y = y0 + dy < out.height ? y0 + dy : out.height - 1;
            const std::uint8_t* p =
                rgba + (std::size_t(y) * std::size_t(out.width) + std::size_t(x)) * 4;
            const int r = p[0], g = p[1], b = p[2];
            rs += r;
            gs += g;
            bs += b;
            if (x == x0 + dx && y == y0 + dy)
                out.y[std::size_t(y) * std::size_t(out.width) + std::size_t(x)] =
                    std::uint8_t((19595 * r + 38470 * g + 7471 * b + 32768) >> 16);
        }
    const std::size_t c = std::size_t(by) * std::size_t((out.width + 1) / 2) + std::size_t(bx);
    // Sums of four pixels: the 16-bit shift grows by 2, and so do the offset and the rounding.
    out.cb[c] =
        std::uint8_t((-11059 * rs - 21709 * gs + 32768 * bs + (512 << 16) + (1 << 17)) >> 18);
    out.cr[c] = std::uint8_t((32768 * rs - 27439 * gs - 5329 * bs + (512 << 16) + (1 << 17)) >> 18);
}

} // namespace svr
