// Deterministic per-voxel noise for the phantoms: a hash of (seed, x, y, z), so any slice of any
// size comes out the same on every machine and in any read order (no rand(), no engine state).
#pragma once

#include <cstdint>

#include "core/hash.h"

namespace svr::phantoms {

using svr::mix32;

// Hash of (seed, y, z), computed once per row; voxelHash adds x.
inline std::uint32_t rowHash(std::uint64_t seed, std::int64_t y, std::int64_t z) {
    std::uint32_t h = mix32(std::uint32_t(seed) ^ mix32(std::uint32_t(seed >> 32) + 0x9e3779b9u));
    h = mix32(h ^ (std::uint32_t(z) * 0x27d4eb2fu));
    return mix32(h + std::uint32_t(y) * 0x165667b1u);
}

inline std::uint32_t voxelHash(std::uint32_t row, std::int64_t x) {
    return mix32(row + std::uint32_t(x) * 0x9e3779b1u);
}

// Triangular noise in (-amplitude, amplitude) from one hash (the sum of two 16-bit uniforms).
inline float triangularNoise(std::uint32_t h, float amplitude) {
    const float k = 1.0f / 65536.0f;
    return amplitude * (float(h & 0xffffu) * k + float(h >> 16) * k - 1.0f);
}

} // namespace svr::phantoms
