#include "eval/subtree_range_provider.h"

#include <algorithm>

namespace svr::eval {

SubtreeRangeProvider::SubtreeRangeProvider(std::shared_ptr<BrickProvider> base)
    : mBase(std::move(base)) {
    const LevelGeometry& g = mBase->geometry();
    if (g.levelCount <= 0) return;
    for (Method m : {Method::Split, Method::Nearest, Method::Linear})
        subtree(BrickKey{m, std::uint8_t(g.levelCount - 1), 0, 0, 0});
}

SubtreeRangeProvider::Range SubtreeRangeProvider::subtree(const BrickKey& key) {
    NodeInfo info = mBase->node(key);
    Range r{0xFFFF, 0};
    if (!info.exists()) return r;
    r = Range{info.minValue, info.maxValue};
    if (key.level > 0) {
        const LevelGeometry& g = mBase->geometry();
        for (int c = 0; c < 8; ++c) {
            std::int64_t x = 2 * std::int64_t(key.x) + (c & 1);
            std::int64_t y = 2 * std::int64_t(key.y) + ((c >> 1) & 1);
            std::int64_t z = 2 * std::int64_t(key.z) + ((c >> 2) & 1);
            if (!g.contains(key.level - 1, x, y, z)) continue;
            Range cr = subtree(BrickKey{key.method, std::uint8_t(key.level - 1), std::uint32_t(x),
                                        std::uint32_t(y), std::uint32_t(z)});
            if (cr.lo > cr.hi) continue;
            r.lo = std::min(r.lo, cr.lo);
            r.hi = std::max(r.hi, cr.hi);
        }
    }
    mRanges[key.pack()] = r;
    return r;
}

NodeInfo SubtreeRangeProvider::node(const BrickKey& key) const {
    NodeInfo info = mBase->node(key);
    if (!info.exists()) return info;
    auto it = mRanges.find(key.pack());
    if (it == mRanges.end()) return info;
    if (!info.uniform()) info.minValue = std::min(info.minValue, it->second.lo);
    info.maxValue = std::max(info.maxValue, it->second.hi);
    return info;
}

} // namespace svr::eval
