// Integer hashing: a 32-bit mix for deterministic pseudo-random data (phantom noise, benchmark
// volumes), and a 64-bit hash of a byte string for comparing data with itself (never stored:
// its values may change between versions).
#pragma once

#include <cstddef>
#include <cstdint>
#include <algorithm>
#include <cstring>

namespace svr {

inline std::uint32_t mix32(std::uint32_t h) {
    h ^= h >> 16;
    h *= 0x85ebca6bu;
    h ^= h >> 13;
    h *= 0xc2b2ae35u;
    h ^= h >> 16;
    return h;
}

// MurmurHash3's 64-bit finaliser.
inline std::uint64_t mix64(std::uint64_t h) {
    h ^= h >> 33;
    h *= 0xff51afd7ed558ccdull;
    h ^= h >> 33;
    h *= 0xc4ceb9fe1a85ec53ull;
    h ^= h >> 33;
    return h;
}

// A 64-bit hash of `size` bytes: two independent multiply-rotate lanes over 8-byte words, the
// tail and the length folded in, then mixed. Several times faster than zlib's crc32 (it only
// has to tell whether bytes read back are the bytes written, not survive a wire).
inline std::uint64_t hashBytes(const std::uint8_t* data, std::size_t size) {
    constexpr std::uint64_t k1 = 0x9e3779b97f4a7c15ull, k2 = 0xc2b2ae3d27d4eb4full;
    std::uint64_t a = k1 ^ size, b = k2;
    std::size_t i = 0;
    auto word = [data](std::size_t at) {
        std::uint64_t w;
        std::memcpy(&w, data + at, sizeof w);
        return w;
    };
    for (; i + 16 <= size; i += 16) {
        a = (a ^ word(i)) * k1;
        a = (a << 31) | (a >> 33);
        b = (b ^ word(i + 8)) * k2;
        b = (b << 29) | (b >> 35);
    }
    std::uint64_t tail = 0;
    if (i < size) std::memcpy(&tail, data + i, std::min<std::size_t>(8, size - i));
    a ^= tail;
    if (i + 8 < size) {
        std::uint64_t more = 0;
        std::memcpy(&more, data + i + 8, size - i - 8);
        b ^= more;
    }
    return mix64(a ^ mix64(b));
}

} // namespace svr
