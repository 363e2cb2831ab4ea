#include "memory_provider.h"

#include <algorithm>

#include "builder/downsample.h"

namespace svr::test {

std::size_t MemoryProvider::index(const Level& l, std::int64_t i, std::int64_t j,
                                  std::int64_t k) const {
    i = std::clamp<std::int64_t>(i, 0, l.dims[0] - 1);
    j = std::clamp<std::int64_t>(j, 0, l.dims[1] - 1);
    k = std::clamp<std::int64_t>(k, 0, l.dims[2] - 1);
    return std::size_t((k * l.dims[1] + j) * l.dims[0] + i);
}

MemoryProvider::MemoryProvider(const MemoryVolume& v) : mInfo(v.info) {
    mGeometry = makeLevelGeometry(mInfo.dims, v.brickEdge);
    bool label = mInfo.kind == VolumeKind::Label;
    for (int level = 0; level < mGeometry.levelCount; ++level) {
        Level l;
        l.dims = mGeometry.voxels[level];
        std::size_t n = std::size_t(l.dims[0] * l.dims[1] * l.dims[2]);
        l.nearest.resize(n);
        l.linear.resize(n);
        l.split.resize(n);
        for (std::int64_t k = 0; k < l.dims[2]; ++k)
            for (std::int64_t j = 0; j < l.dims[1]; ++j)
                for (std::int64_t i = 0; i < l.dims[0]; ++i) {
                    std::size_t at = index(l, i, j, k);
                    if (level == 0) {
                        std::uint16_t x = v.value(int(i), int(j), int(k));
                        l.nearest[at] = l.linear[at] = x;
                        l.split[at] = makeUniformVoxel(x);
                    } else {
                        const Level& c = mLevels[std::size_t(level - 1)];
                        std::uint16_t nv[8], lv[8];
                        float sum = 0.f;
                        for (int q = 0; q < 8; ++q) {
                            std::size_t ci = index(c, 2 * i + (q & 1), 2 * j + ((q >> 1) & 1),
                                                   2 * k + ((q >> 2) & 1));
                            nv[q] = c.nearest[ci];
                            lv[q] = c.linear[ci];
                            sum += 0.5f * (float(c.split[ci].front) + float(c.split[ci].back));
                        }
                        l.nearest[at] = label ? majorityOf8(nv) : medianOf8(nv);
                        l.linear[at] = averageOf8(lv);
                        l.split[at] = label ? makeUniformVoxel(majorityOf8(nv))
                                            : makeUniformVoxel(std::uint16_t(sum / 8.f + 0.5f));
                    }
                    SplitVoxel custom;
                    if (v.splitOverride && v.splitOverride(level, int(i), int(j), int(k), custom))
                        l.split[at] = custom;
                }
        mLevels.push_back(std::move(l));
    }
    for (int m = 0; m < kMethodCount; ++m)
        for (int level = 0; level < mGeometry.levelCount; ++level)
            for (std::int64_t z = 0; z < mGeometry.bricks[level][2]; ++z)
                for (std::int64_t y = 0; y < mGeometry.bricks[level][1]; ++y)
                    for (std::int64_t x = 0; x < mGeometry.bricks[level][0]; ++x) {
                        BrickKey key{Method(m), std::uint8_t(level), std::uint32_t(x),
                                     std::uint32_t(y), std::uint32_t(z)};
                        auto b = std::make_shared<Brick>(makeBrick(key));
                        NodeInfo info;
                        info.flags = NodeInfo::kNodeExists | (b->uniform ? NodeInfo::kNodeUniform : 0);
                        info.minValue = b->minValue;
                        info.maxValue = b->maxValue;
                        mNodes[key.pack()] = info;
                        mBricks[key.pack()] = b;
                    }
    for (int m = 0; m < kMethodCount; ++m) {
        std::vector<NodeInfo> levels[kMaxLevels];
        for (int level = 0; level < mGeometry.levelCount; ++level)
            for (std::int64_t i = 0; i < mGeometry.brickCount(level); ++i)
                levels[level].push_back(mNodes[keyOf(Method(m), level, i).pack()]);
        fillSubtreeRanges(mGeometry, levels);
        for (int level = 0; level < mGeometry.levelCount; ++level)
            for (std::int64_t i = 0; i < mGeometry.brickCount(level); ++i)
                mNodes[keyOf(Method(m), level, i).pack()] = levels[level][std::size_t(i)];
    }
}

BrickKey MemoryProvider::keyOf(Method m, int level, std::int64_t index) const {
    const auto& b = mGeometry.bricks[std::size_t(level)];
    return BrickKey{m, std::uint8_t(level), std::uint32_t(index % b[0]), std::uint32_t((index / b[0]) % b[1]),
                    std::uint32_t(index / (b[0] * b[1]))};
}

Brick MemoryProvider::makeBrick(const BrickKey& key) const {
    const Level& l = mLevels[key.level];
    Brick b;
    b.key = key;
    b.edge = mGeometry.brickEdge;
    b.apron = key.method == Method::Linear ? 1 : 0;
    int s = b.stride();
    std::int64_t base[3] = {std::int64_t(key.x) * b.edge, std::int64_t(key.y) * b.edge,
                            std::int64_t(key.z) * b.edge};
    std::uint16_t lo = 65535, hi = 0;
    for (int k = 0; k < s; ++k)
        for (int j = 0; j < s; ++j)
            for (int i = 0; i < s; ++i) {
                std::size_t at = index(l, base[0] + i - b.apron, base[1] + j - b.apron,
                                       base[2] + k - b.apron);
                if (key.method == Method::Split) {
                    SplitVoxel v = l.split[at];
                    b.split.push_back(v);
                    lo = std::min({lo, v.front, v.back});
                    hi = std::max({hi, v.front, v.back});
                } else {
                    std::uint16_t v = key.method == Method::Linear ? l.linear[at] : l.nearest[at];
                    b.values.push_back(v);
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                }
            }
    b.minValue = lo;
    b.maxValue = hi;
    bool allSame = lo == hi;
    if (allSame) {
        b.uniform = true;
        b.uniformValue = lo;
        b.split.clear();
        b.values.clear();
    }
    return b;
}

NodeInfo MemoryProvider::node(const BrickKey& key) const {
    ++mNodeCalls;
    auto it = mNodes.find(key.pack());
    return it == mNodes.end() ? NodeInfo{} : it->second;
}

BrickPtr MemoryProvider::brick(const BrickKey& key) {
    ++mBrickCalls;
    auto it = mBricks.find(key.pack());
    if (it == mBricks.end()) return nullptr;
    return it->second;
}

} // namespace svr::test
