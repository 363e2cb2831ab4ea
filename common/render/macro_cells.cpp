#include "render/macro_cells.h"

#include <algorithm>

#include "render/transfer_function.h"

namespace svr {

std::vector<std::uint32_t> macroCellRanges(const Brick& b, int margin) {
    if (b.uniform) return {};
    const int cells = macroCellsPerEdge(b.edge), s = b.stride();
    const bool split = !b.split.empty();
    std::vector<std::uint32_t> out(std::size_t(cells) * cells * cells);
    // Core voxel (i, j, k) lives at array index i + apron; the array spans [-apron, edge + apron).
    auto clampIndex = [&](int v) { return std::clamp(v, -b.apron, b.edge - 1 + b.apron) + b.apron; };
    for (int ck = 0; ck < cells; ++ck)
        for (int cj = 0; cj < cells; ++cj)
            for (int ci = 0; ci < cells; ++ci) {
                const int lo[3] = {ci * kMacroCell - margin, cj * kMacroCell - margin,
                                   ck * kMacroCell - margin};
                int x0 = clampIndex(lo[0]), x1 = clampIndex(lo[0] + kMacroCell - 1 + 2 * margin);
                int y0 = clampIndex(lo[1]), y1 = clampIndex(lo[1] + kMacroCell - 1 + 2 * margin);
                int z0 = clampIndex(lo[2]), z1 = clampIndex(lo[2] + kMacroCell - 1 + 2 * margin);
                std::uint16_t mn = 0xffff, mx = 0;
                for (int z = z0; z <= z1; ++z)
                    for (int y = y0; y <= y1; ++y) {
                        const std::size_t row = (std::size_t(z) * s + std::size_t(y)) * s;
                        for (int x = x0; x <= x1; ++x) {
                            if (split) {
                                const SplitVoxel& v = b.split[row + std::size_t(x)];
                                mn = std::min({mn, v.front, v.back});
                                mx = std::max({mx, v.front, v.back});
                            } else {
                                const std::uint16_t v = b.values[row + std::size_t(x)];
                                mn = std::min(mn, v);
                                mx = std::max(mx, v);
                            }
                        }
                    }
                out[(std::size_t(ck) * cells + std::size_t(cj)) * cells + std::size_t(ci)] =
                    std::uint32_t(mn) | (std::uint32_t(mx) << 16);
            }
    return out;
}

void markOccupied(const std::vector<std::uint32_t>& ranges, const TransferFunction& tf,
                  std::uint8_t* out) {
    for (std::size_t i = 0; i < ranges.size(); ++i)
        out[i] = tf.anyOpaque(std::uint16_t(ranges[i] & 0xffff), std::uint16_t(ranges[i] >> 16))
                     ? 1
                     : 0;
}

} // namespace svr
