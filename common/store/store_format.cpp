#include "store/store_format.h"

#include <cstring>

#include <zlib.h>

namespace svr::store {

namespace {

constexpr std::uint8_t kMetaMagic[4] = {'S', 'V', 'R', 'M'};
constexpr std::size_t kMetaHeader = 20;
constexpr std::uint8_t kNodeMagic[4] = {'S', 'V', 'R', 'N'};
constexpr std::size_t kNodeHeader = 28;
constexpr std::size_t kNodeEntry = 6;

} // namespace

std::uint32_t crc32Of(const void* data, std::size_t size) {
    // zlib's crc32 takes uInt lengths; feed large buffers in pieces.
    uLong crc = crc32(0L, Z_NULL, 0);
    auto p = static_cast<const Bytef*>(data);
    while (size > 0) {
        uInt piece = uInt(size > (1u << 30) ? (1u << 30) : size);
        crc = crc32(crc, p, piece);
        p += piece;
        size -= piece;
    }
    return std::uint32_t(crc);
}

DbKey brickDbKey(const BrickKey& key) {
    DbKey k;
    putBe64(k.data(), key.pack());
    return k;
}

DbKey metadataDbKey() { return DbKey{{0xFF, 'S', 'V', 'R', 'M', 'E', 'T', 'A'}}; }

DbKey nodeIndexDbKey(Method method, int level) {
    return DbKey{{0xFE, 'N', 'O', 'D', 'E', 'X', std::uint8_t(method), std::uint8_t(level)}};
}

KeyKind classifyDbKey(const std::uint8_t* key, std::size_t size) {
    if (size != 8) return KeyKind::Unknown;
    if ((key[0] >> 6) != 3) return KeyKind::Brick;
    DbKey k;
    std::memcpy(k.data(), key, 8);
    if (k == metadataDbKey()) return KeyKind::Metadata;
    if (key[6] < kMethodCount && key[7] < kMaxLevels &&
        k == nodeIndexDbKey(Method(key[6]), key[7]))
        return KeyKind::NodeIndex;
    return KeyKind::Unknown;
}

std::string brickName(const BrickKey& key) {
    const char* method = unsigned(key.method) < unsigned(kMethodCount) ? toString(key.method) : "?";
    return std::string(method) + "/" + std::to_string(key.level) + "/(" + std::to_string(key.x) +
           "," + std::to_string(key.y) + "," + std::to_string(key.z) + ")";
}

Bytes encodeMetadataRecord(const DatasetMetadata& metadata, std::uint32_t version) {
    std::string text = metadata.toJson().dump();
    Bytes out(kMetaHeader + text.size());
    std::memcpy(out.data(), kMetaMagic, 4);
    putLe32(&out[4], version);
    putLe32(&out[8], std::uint32_t(text.size()));
    putLe32(&out[12], crc32Of(text.data(), text.size()));
    putLe32(&out[16], crc32Of(out.data(), 16));
    std::memcpy(out.data() + kMetaHeader, text.data(), text.size());
    return out;
}

DatasetMetadata decodeMetadataRecord(const std::uint8_t* data, std::size_t size) {
    if (size < 8 || std::memcmp(data, kMetaMagic, 4) != 0)
        throw FormatError("the metadata record is not an svr metadata record");
    // Bytes 0..7 (magic, version) keep their meaning in every version, so a dataset of another
    // version is named as such rather than as damaged.
    std::uint32_t version = getLe32(data + 4);
    if (version != std::uint32_t(kFormatVersion))
        throw FormatError("dataset format version " + std::to_string(version) +
                          ", this svr reads format version " + std::to_string(kFormatVersion) +
                          " (rebuild the dataset)");
    if (size < kMetaHeader || getLe32(data + 16) != crc32Of(data, 16))
        throw FormatError("metadata record header checksum mismatch");
    std::uint32_t length = getLe32(data + 8);
    if (length != size - kMetaHeader)
        throw FormatError("metadata record length mismatch");
    if (getLe32(data + 12) != crc32Of(data + kMetaHeader, length))
        throw FormatError("metadata checksum mismatch");
    nlohmann::json j;
    try {
        j = nlohmann::json::parse(data + kMetaHeader, data + size);
    } catch (const nlohmann::json::exception& e) {
        throw FormatError(std::string("metadata is not valid JSON: ") + e.what());
    }
    DatasetMetadata m;
    try {
        m = DatasetMetadata::fromJson(j);
    } catch (const std::exception& e) {
        throw FormatError(e.what());
    }
    if (m.formatVersion != kFormatVersion)
        throw FormatError("metadata JSON says format version " + std::to_string(m.formatVersion) +
                          " but its record header says " + std::to_string(version));
    return m;
}

Bytes encodeNodeIndexRecord(Method method, int level, const std::array<std::int64_t, 3>& bricks,
                            const std::vector<NodeInfo>& nodes) {
    Bytes out(kNodeHeader + nodes.size() * kNodeEntry);
    std::memcpy(out.data(), kNodeMagic, 4);
    out[4] = std::uint8_t(method);
    out[5] = std::uint8_t(level);
    putLe16(&out[6], std::uint16_t(kNodeEntry));
    for (int a = 0; a < 3; ++a) putLe32(&out[8 + 4 * a], std::uint32_t(bricks[a]));
    std::uint8_t* e = out.data() + kNodeHeader;
    for (const NodeInfo& n : nodes) {
        putLe16(e, n.minValue);
        putLe16(e + 2, n.maxValue);
        e[4] = n.flags;
        e[5] = n.splitPercent;
        e += kNodeEntry;
    }
    putLe32(&out[20], crc32Of(out.data() + kNodeHeader, nodes.size() * kNodeEntry));
    putLe32(&out[24], crc32Of(out.data(), 24));
    return out;
}

std::vector<NodeInfo> decodeNodeIndexRecord(const std::uint8_t* data, std::size_t size,
                                            Method method, int level,
                                            const std::array<std::int64_t, 3>& bricks) {
    if (size < kNodeHeader || std::memcmp(data, kNodeMagic, 4) != 0)
        throw FormatError("node index record is not an svr node index record");
    if (getLe32(data + 24) != crc32Of(data, 24))
        throw FormatError("node index record header checksum mismatch");
    if (data[4] != std::uint8_t(method) || data[5] != std::uint8_t(level) ||
        getLe16(data + 6) != kNodeEntry)
        throw FormatError("node index record names another method or level");
    std::size_t count = 1;
    for (int a = 0; a < 3; ++a) {
        if (getLe32(data + 8 + 4 * a) != std::uint32_t(bricks[a]))
            throw FormatError("node index record does not match the level geometry");
        count *= std::size_t(bricks[a]);
    }
    if (size != kNodeHeader + count * kNodeEntry)
        throw FormatError("node index record length mismatch");
    if (getLe32(data + 20) != crc32Of(data + kNodeHeader, count * kNodeEntry))
        throw FormatError("node index checksum mismatch");
    std::vector<NodeInfo> nodes(count);
    const std::uint8_t* e = data + kNodeHeader;
    for (NodeInfo& n : nodes) {
        n.minValue = getLe16(e);
        n.maxValue = getLe16(e + 2);
        n.flags = e[4];
        n.splitPercent = e[5];
        bool sane = (n.flags & ~(NodeInfo::kNodeExists | NodeInfo::kNodeUniform)) == 0 &&
                    n.splitPercent <= 100 &&
                    (n.exists() ? n.minValue <= n.maxValue : n.flags == 0);
        if (!sane) throw FormatError("node index holds an impossible entry");
        e += kNodeEntry;
    }
    return nodes;
}

} // namespace svr::store
