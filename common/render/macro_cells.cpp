#include "render/macro_cells.h"

#include <algorithm>
#include <numeric>

#include "render/transfer_function.h"

namespace svr {

std::vector<std::uint32_t> macroCellRanges(const Brick& b, int margin) {
    if (b.uniform) return {};
    const int cells = macroCellsPerEdge(b.edge), s = b.stride(), apron = b.apron;
    const bool split = !b.split.empty();
    // A cell's window, core voxels [c K - margin, c K + K + margin) (clamped to the array), is a
    // whole number of blocks of `side` = gcd(K, 2 margin) voxels on a grid offset by -margin:
    // the blocks' ranges are taken once, and each cell joins those of its window.
    const int side = std::gcd(kMacroCell, 2 * margin == 0 ? kMacroCell : 2 * margin);
    const int blocks = (cells * kMacroCell + 2 * margin) / side; // per axis
    const int perWindow = (kMacroCell + 2 * margin) / side, perCell = kMacroCell / side;
    auto voxelRange = [&](std::size_t i, std::uint16_t& mn, std::uint16_t& mx) {
        if (split) {
            const SplitVoxel& v = b.split[i];
            mn = std::min({mn, v.front, v.back});
            mx = std::max({mx, v.front, v.back});
        } else {
            mn = std::min(mn, b.values[i]);
            mx = std::max(mx, b.values[i]);
        }
    };
    // Block (bi, bj, bk): core voxels [bi side - margin, + side) per axis, those in the array.
    auto clampedSpan = [&](int block, int& first, int& end) {
        first = std::max(-apron, block * side - margin) + apron;
        end = std::min(b.edge + apron, block * side - margin + side) + apron; // array indices
    };
    std::vector<std::uint32_t> blockRange(std::size_t(blocks) * blocks * blocks);
    for (int bk = 0; bk < blocks; ++bk) {
        int z0, z1;
        clampedSpan(bk, z0, z1);
        for (int bj = 0; bj < blocks; ++bj) {
            int y0, y1;
            clampedSpan(bj, y0, y1);
            for (int bi = 0; bi < blocks; ++bi) {
                int x0, x1;
                clampedSpan(bi, x0, x1);
                std::uint16_t mn = 0xffff, mx = 0; // empty: a block wholly outside the array
                for (int z = z0; z < z1; ++z)
                    for (int y = y0; y < y1; ++y) {
                        const std::size_t row = (std::size_t(z) * s + std::size_t(y)) * s;
                        for (int x = x0; x < x1; ++x) voxelRange(row + std::size_t(x), mn, mx);
                    }
                blockRange[(std::size_t(bk) * blocks + std::size_t(bj)) * blocks + std::size_t(bi)] =
                    std::uint32_t(mn) | (std::uint32_t(mx) << 16);
            }
        }
    }
    std::vector<std::uint32_t> out(std::size_t(cells) * cells * cells);
    for (int ck = 0; ck < cells; ++ck)
        for (int cj = 0; cj < cells; ++cj)
            for (int ci = 0; ci < cells; ++ci) {
                std::uint32_t mn = 0xffff, mx = 0;
                for (int k = ck * perCell; k < ck * perCell + perWindow; ++k)
                    for (int j = cj * perCell; j < cj * perCell + perWindow; ++j)
                        for (int i = ci * perCell; i < ci * perCell + perWindow; ++i) {
                            const std::uint32_t r =
                                blockRange[(std::size_t(k) * blocks + std::size_t(j)) * blocks + std::size_t(i)];
                            mn = std::min(mn, r & 0xffffu);
                            mx = std::max(mx, r >> 16);
                        }
                out[(std::size_t(ck) * cells + std::size_t(cj)) * cells + std::size_t(ci)] = mn | (mx << 16);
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
