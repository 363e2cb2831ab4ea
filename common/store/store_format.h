// Byte layouts of the records in a dataset's bricks.db (docs/FORMAT.md): the keys, the metadata
// record and the node-index records. Pure functions over bytes, shared by the writer, the store
// and the tests; they throw FormatError with a reason and leave naming the dataset to the caller.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "octree/brick.h"
#include "store/dataset_metadata.h"

namespace svr::store {

constexpr const char* kDatabaseFile = "bricks.db";

using Bytes = std::vector<std::uint8_t>;
using DbKey = std::array<std::uint8_t, 8>;

// A record that does not decode. The message is the reason only ("payload CRC mismatch").
class FormatError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

std::uint32_t crc32Of(const void* data, std::size_t size);

// Little-endian field access (every multi-byte field inside a value is little-endian; keys
// are big-endian so that the btree's byte order is their numeric order).
inline void putLe16(std::uint8_t* p, std::uint16_t v) {
    p[0] = std::uint8_t(v);
    p[1] = std::uint8_t(v >> 8);
}
inline void putLe32(std::uint8_t* p, std::uint32_t v) {
    for (int i = 0; i < 4; ++i) p[i] = std::uint8_t(v >> (8 * i));
}
inline std::uint16_t getLe16(const std::uint8_t* p) { return std::uint16_t(p[0] | (p[1] << 8)); }
inline std::uint32_t getLe32(const std::uint8_t* p) {
    return std::uint32_t(p[0]) | (std::uint32_t(p[1]) << 8) | (std::uint32_t(p[2]) << 16) |
           (std::uint32_t(p[3]) << 24);
}
inline void putBe64(std::uint8_t* p, std::uint64_t v) {
    for (int i = 0; i < 8; ++i) p[i] = std::uint8_t(v >> (56 - 8 * i));
}
inline std::uint64_t getBe64(const std::uint8_t* p) {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
    return v;
}

// Keys. Bricks: BrickKey::pack() big-endian; its top two bits are the method (0..2). The other
// records use top bits 11 (method 3, never a brick): 0xFF "SVRMETA" and 0xFE "NODEX" m L.
DbKey brickDbKey(const BrickKey& key);
DbKey metadataDbKey();
DbKey nodeIndexDbKey(Method method, int level);
enum class KeyKind { Brick, Metadata, NodeIndex, Unknown };
KeyKind classifyDbKey(const std::uint8_t* key, std::size_t size);

// "split/2/(3,1,0)" for messages.
std::string brickName(const BrickKey& key);

// Metadata record: 20-byte header (magic "SVRM", version, JSON length, JSON CRC, header CRC)
// and the JSON text. `version` is a parameter so tests can write other versions.
Bytes encodeMetadataRecord(const DatasetMetadata& metadata, std::uint32_t version = kFormatVersion);
DatasetMetadata decodeMetadataRecord(const std::uint8_t* data, std::size_t size);

// Node-index record of one (method, level): a 28-byte header (magic "SVRN", method, level,
// entry size, bricks per axis, entries CRC, header CRC) and 6 bytes per brick, x fastest.
Bytes encodeNodeIndexRecord(Method method, int level, const std::array<std::int64_t, 3>& bricks,
                            const std::vector<NodeInfo>& nodes);
std::vector<NodeInfo> decodeNodeIndexRecord(const std::uint8_t* data, std::size_t size,
                                            Method method, int level,
                                            const std::array<std::int64_t, 3>& bricks);

// Whether (method, level) has its own brick records. Level 0 is the source values, stored once
// as Nearest level 0: Split level 0 is served from it voxel for voxel, Linear level 0 from it
// and its neighbours' apron voxels (store/linear_apron.h).
inline bool storedLevel(Method method, int level) { return level > 0 || method == Method::Nearest; }

// Whether (method, level) has its own node index record: every stored level, and Linear level
// 0, whose exact ranges (the apron included) the builder records so that empty-space skipping
// keeps its precision; Split level 0 answers from Nearest's.
inline bool hasNodeIndex(Method method, int level) { return level > 0 || method != Method::Split; }

} // namespace svr::store
