// A 32-bit integer hash for deterministic pseudo-random data (phantom noise, benchmark
// volumes): MurmurHash3's finaliser, every input bit affects every output bit.
#pragma once

#include <cstdint>

namespace svr {

inline std::uint32_t mix32(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

} // namespace svr
