// Names a brick of the octree database: (method, level, bx, by, bz), packed into 64 bits.
//
//   bit 63..62  method (0 split, 1 nearest, 2 linear)
//   bit 61..57  level (0 = full resolution)
//   bit 56..0   Morton code of (bx, by, bz), 19 bits each, x in the lowest bit of each triple
//
// Stored big-endian as the Berkeley DB key, so the btree's byte order is this numeric order:
// all bricks of one method and level together, spatial neighbours near each other on disk.
#pragma once

#include <cstdint>

#include "core/hostdev.h"

namespace svr {

enum class Method : std::uint8_t { Split = 0, Nearest = 1, Linear = 2 };
constexpr int kMethodCount = 3;

const char* toString(Method method);
// Parses "split", "nearest", "linear"; throws svr::Error otherwise.
Method parseMethod(const char* text);

SVR_HOSTDEV inline std::uint64_t spreadBits3(std::uint32_t v) {
    std::uint64_t x = v & 0x7ffff; // 19 bits
    x = (x | (x << 32)) & 0x001f00000000ffffull;
    x = (x | (x << 16)) & 0x001f0000ff0000ffull;
    x = (x | (x << 8)) & 0x100f00f00f00f00full;
    x = (x | (x << 4)) & 0x10c30c30c30c30c3ull;
    x = (x | (x << 2)) & 0x1249249249249249ull;
    return x;
}

SVR_HOSTDEV inline std::uint32_t compactBits3(std::uint64_t x) {
    x &= 0x1249249249249249ull;
    x = (x | (x >> 2)) & 0x10c30c30c30c30c3ull;
    x = (x | (x >> 4)) & 0x100f00f00f00f00full;
    x = (x | (x >> 8)) & 0x001f0000ff0000ffull;
    x = (x | (x >> 16)) & 0x001f00000000ffffull;
    x = (x | (x >> 32)) & 0x7ffffull;
    return std::uint32_t(x);
}

struct BrickKey {
    Method method = Method::Split;
    std::uint8_t level = 0;
    std::uint32_t x = 0, y = 0, z = 0; // brick coordinates at this level, each < 2^19

    SVR_HOSTDEV std::uint64_t pack() const {
        return (std::uint64_t(method) << 62) | (std::uint64_t(level & 31) << 57) |
               spreadBits3(x) | (spreadBits3(y) << 1) | (spreadBits3(z) << 2);
    }
    SVR_HOSTDEV static BrickKey unpack(std::uint64_t code) {
        BrickKey k;
        k.method = Method((code >> 62) & 3);
        k.level = std::uint8_t((code >> 57) & 31);
        k.x = compactBits3(code);
        k.y = compactBits3(code >> 1);
        k.z = compactBits3(code >> 2);
        return k;
    }
    SVR_HOSTDEV bool operator==(const BrickKey& o) const {
        return method == o.method && level == o.level && x == o.x && y == o.y && z == o.z;
    }
    SVR_HOSTDEV bool operator!=(const BrickKey& o) const { return !(*this == o); }
};

} // namespace svr
