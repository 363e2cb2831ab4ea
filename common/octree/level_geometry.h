// The shape of the octree: how many voxels and bricks each level has.
//
// Level 0 is the source grid. A voxel of level L+1 covers 2x2x2 voxels of level L, so level L
// has ceil(dims / 2^L) voxels per axis; a brick holds edge^3 voxels of its level (32 by default)
// and brick (bx,by,bz) of level L covers level-L voxels [b*edge, (b+1)*edge). Levels go on until
// one brick covers the whole volume. Brick (x,y,z) of level L has as children the up to 8 bricks
// (2x+i, 2y+j, 2z+k) of level L-1 that exist.
#pragma once

#include <array>
#include <cstdint>

#include "core/hostdev.h"

namespace svr {

constexpr int kMaxLevels = 20;

struct LevelGeometry {
    int brickEdge = 32;
    int levelCount = 0;
    std::array<std::array<std::int64_t, 3>, kMaxLevels> voxels{}; // voxels per axis at level L
    std::array<std::array<std::int64_t, 3>, kMaxLevels> bricks{}; // bricks per axis at level L

    std::int64_t brickCount(int level) const {
        return bricks[level][0] * bricks[level][1] * bricks[level][2];
    }
    // The same levels (the arrays past levelCount are not compared).
    bool sameAs(const LevelGeometry& o) const {
        if (brickEdge != o.brickEdge || levelCount != o.levelCount) return false;
        for (int l = 0; l < levelCount; ++l)
            if (voxels[l] != o.voxels[l] || bricks[l] != o.bricks[l]) return false;
        return true;
    }
    bool contains(int level, std::int64_t x, std::int64_t y, std::int64_t z) const {
        return level >= 0 && level < levelCount && x >= 0 && y >= 0 && z >= 0 &&
               x < bricks[level][0] && y < bricks[level][1] && z < bricks[level][2];
    }
};

inline LevelGeometry makeLevelGeometry(const std::array<std::int64_t, 3>& dims, int brickEdge) {
    LevelGeometry g;
    g.brickEdge = brickEdge;
    std::array<std::int64_t, 3> v = dims;
    for (int level = 0; level < kMaxLevels; ++level) {
        g.voxels[level] = v;
        bool single = true;
        for (int a = 0; a < 3; ++a) {
            g.bricks[level][a] = (v[a] + brickEdge - 1) / brickEdge;
            single = single && g.bricks[level][a] == 1;
        }
        g.levelCount = level + 1;
        if (single) break;
        for (int a = 0; a < 3; ++a) v[a] = (v[a] + 1) / 2;
    }
    return g;
}

} // namespace svr
