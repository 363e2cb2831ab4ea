#include "store/linear_apron.h"

#include <algorithm>
#include <array>
#include <vector>

#include "core/error.h"
#include "store/store_format.h"

namespace svr::store {

namespace {

// Where output index t (0 .. edge + 1) of an apron-1 axis reads: the brick offset (-1, 0, 1)
// and the voxel within that brick, for the coordinate clamped to the volume (so past the
// volume's first or last voxel the apron repeats the border voxel, as Brick's convention says).
struct AxisSource {
    int offset;
    int voxel;
};

// alone: the brick's own voxels only, clamped to it as well (a neighbour lent nothing).
AxisSource axisSource(int t, int edge, std::int64_t brick, std::int64_t voxels, bool alone) {
    std::int64_t g = brick * edge + t - 1;
    g = g < 0 ? 0 : (g >= voxels ? voxels - 1 : g);
    if (alone) g = std::clamp<std::int64_t>(g, brick * edge, brick * edge + edge - 1);
    return {int(g / edge - brick), int(g % edge)};
}

int slot(int ox, int oy, int oz) { return ((oz + 1) * 3 + (oy + 1)) * 3 + (ox + 1); }

} // namespace

Brick nearestWithApron(const LevelGeometry& geometry, const BrickKey& key,
                       const std::function<BrickPtr(const BrickKey&)>& nearestAt) {
    const int edge = geometry.brickEdge;
    const int level = key.level;
    const auto& counts = geometry.bricks[std::size_t(level)];
    const std::array<std::int64_t, 3> at = {key.x, key.y, key.z};

    // The 3x3x3 neighbourhood, each brick asked for once; absent slots are never read.
    std::array<BrickPtr, 27> sources;
    bool alone = false; // a neighbour lent nothing: the brick's own border all round
    bool allUniform = true;
    std::uint16_t value = 0;
    bool first = true;
    for (int oz = -1; oz <= 1; ++oz)
        for (int oy = -1; oy <= 1; ++oy)
            for (int ox = -1; ox <= 1; ++ox) {
                const std::array<int, 3> o = {ox, oy, oz};
                bool inside = true;
                for (int a = 0; a < 3; ++a)
                    inside = inside && at[a] + o[a] >= 0 && at[a] + o[a] < counts[a];
                if (!inside) continue;
                BrickKey k{Method::Nearest, std::uint8_t(level), std::uint32_t(at[0] + ox), std::uint32_t(at[1] + oy),
                           std::uint32_t(at[2] + oz)};
                BrickPtr p = nearestAt(k);
                if (!p) {
                    alone = true;
                    continue;
                }
                const std::uint16_t v = p->uniform ? p->uniformValue : 0;
                allUniform = allUniform && p->uniform && (first || v == value);
                value = first ? v : value;
                first = false;
                sources[std::size_t(slot(ox, oy, oz))] = std::move(p);
            }

    Brick b;
    b.key = key;
    b.key.method = Method::Nearest;
    b.edge = edge;
    b.apron = 1;
    if (!sources[std::size_t(slot(0, 0, 0))])
        throw Error("brick " + brickName(key) + " itself is not available for its apron");
    if (alone) { // only the brick itself counts
        const Brick& self = *sources[std::size_t(slot(0, 0, 0))];
        allUniform = self.uniform;
        value = self.uniformValue;
    }
    if (allUniform) {
        b.uniform = true;
        b.uniformValue = b.minValue = b.maxValue = value;
        return b;
    }
    const int stride = b.stride();
    std::array<std::vector<AxisSource>, 3> axes;
    for (int a = 0; a < 3; ++a)
        for (int t = 0; t < stride; ++t)
            axes[std::size_t(a)].push_back(axisSource(t, edge, at[std::size_t(a)], geometry.voxels[std::size_t(level)][std::size_t(a)], alone));
    b.values.resize(b.voxelCount());
    std::uint16_t* out = b.values.data();
    for (const AxisSource& sz : axes[2])
        for (const AxisSource& sy : axes[1]) {
            const Brick* row[3];
            std::size_t rowStart = (std::size_t(sz.voxel) * std::size_t(edge) + std::size_t(sy.voxel)) * std::size_t(edge);
            for (int ox = -1; ox <= 1; ++ox) row[ox + 1] = sources[std::size_t(slot(ox, sy.offset, sz.offset))].get();
            for (const AxisSource& sx : axes[0]) {
                const Brick& src = *row[sx.offset + 1];
                *out++ = src.uniform ? src.uniformValue : src.values[rowStart + std::size_t(sx.voxel)];
            }
        }
    const auto [lo, hi] = std::minmax_element(b.values.begin(), b.values.end());
    b.minValue = *lo;
    b.maxValue = *hi;
    if (b.minValue == b.maxValue) { // neighbours not uniform, but the apron they lend is
        b.uniform = true;
        b.uniformValue = b.minValue;
        b.values.clear();
        b.values.shrink_to_fit();
    }
    return b;
}

Brick linearFromNearest(const LevelGeometry& geometry, const BrickKey& key,
                        const std::function<BrickPtr(const BrickKey&)>& nearestAt) {
    BrickKey nearest = key;
    nearest.method = Method::Nearest;
    nearest.level = 0;
    Brick b = nearestWithApron(geometry, nearest, nearestAt);
    b.key.method = Method::Linear;
    return b;
}

} // namespace svr::store
