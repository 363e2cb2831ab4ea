#include "octree/brick.h"

#include <algorithm>

namespace svr {

void fillSubtreeRanges(const LevelGeometry& g, std::vector<NodeInfo>* levels) {
    for (int level = 0; level < g.levelCount; ++level) {
        const auto& b = g.bricks[std::size_t(level)];
        std::vector<NodeInfo>& nodes = levels[level];
        for (std::int64_t z = 0; z < b[2]; ++z)
            for (std::int64_t y = 0; y < b[1]; ++y)
                for (std::int64_t x = 0; x < b[0]; ++x) {
                    NodeInfo& n = nodes[std::size_t((z * b[1] + y) * b[0] + x)];
                    n.subtreeMin = n.minValue;
                    n.subtreeMax = n.maxValue;
                    if (level == 0) continue;
                    const auto& cb = g.bricks[std::size_t(level - 1)];
                    const std::vector<NodeInfo>& children = levels[level - 1];
                    for (int c = 0; c < 8; ++c) {
                        std::int64_t cx = 2 * x + (c & 1), cy = 2 * y + ((c >> 1) & 1), cz = 2 * z + (c >> 2);
                        if (cx >= cb[0] || cy >= cb[1] || cz >= cb[2]) continue;
                        const NodeInfo& child = children[std::size_t((cz * cb[1] + cy) * cb[0] + cx)];
                        if (!child.exists()) continue;
                        n.subtreeMin = std::min(n.subtreeMin, child.subtreeMin);
                        n.subtreeMax = std::max(n.subtreeMax, child.subtreeMax);
                    }
                }
    }
}

} // namespace svr
