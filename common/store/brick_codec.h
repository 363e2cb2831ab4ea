// The brick record: a 40-byte header and the LZO1X-1 compressed payload (docs/FORMAT.md has the
// bytes). encodeBrick also computes the brick's NodeInfo; decodeBrick checks every field, the
// header CRC, the exact decoded size and the payload CRC before it returns a brick.
#pragma once

#include <cstddef>
#include <cstdint>

#include "octree/brick.h"
#include "store/store_format.h"

namespace svr::store {

constexpr std::uint8_t kBrickMagic = 0xB1; // high nibble B(rick), low nibble record version 1
constexpr std::size_t kBrickHeaderSize = 40;

enum class BrickEncoding : std::uint8_t {
    Uniform = 0,  // no payload: the brick is `base`
    Values8 = 1,  // stride^3 bytes, value - base
    Values16 = 2, // stride^3 low bytes, then stride^3 high bytes
    Split8 = 3,   // F - base (N bytes), split mask, B - base of split voxels, their planes
    Split16 = 4,  // the same with 16-bit F and B (low-byte plane, high-byte plane)
};

enum class BrickCodec : std::uint8_t { None = 0, Lzo1x1 = 1 };

struct EncodedBrick {
    Bytes record;
    NodeInfo node;
    BrickEncoding encoding = BrickEncoding::Uniform;
    std::uint32_t decodedBytes = 0;
};

// Checks the brick's shape (method, apron, array sizes, edge <= 255; Split level 0 is never
// stored) and throws svr::Error naming the brick when it is malformed. A brick whose voxels are
// all equal is stored as uniform whatever its `uniform` flag says; min/max are recomputed.
EncodedBrick encodeBrick(const Brick& brick);

// The payload layout before compression, exposed for the benchmark's layout comparison.
Bytes packPayload(const Brick& brick, BrickEncoding encoding, std::uint16_t base);

// Decodes a record read under `key`. Throws FormatError with the reason on any mismatch.
Brick decodeBrick(const std::uint8_t* data, std::size_t size, const BrickKey& key);

// The NodeInfo a decoded brick has (the writer's and the verifier's common definition).
NodeInfo nodeInfoOf(const Brick& brick);

// Level 0 of the split method from level 0 of nearest: every voxel uniform F = B = value.
Brick splitFromNearest(const Brick& nearest);

} // namespace svr::store
