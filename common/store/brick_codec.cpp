#include "store/brick_codec.h"

#include <algorithm>
#include <cstring>
#include <mutex>

#include <lzo/lzo1x.h>

#include "core/error.h"

namespace svr::store {

namespace {

void ensureLzo() {
    static std::once_flag once;
    static int status = LZO_E_OK;
    std::call_once(once, [] { status = lzo_init(); });
    if (status != LZO_E_OK) throw Error("LZO failed to initialise (lzo_init)");
}

bool isPlainUniform(const SplitVoxel& v) { return v.front == v.back && v.plane == 0; }

int expectedApron(Method method) { return method == Method::Linear ? 1 : 0; }

std::size_t maskBytes(std::size_t n) { return (n + 7) / 8; }

Error brickError(const BrickKey& key, const std::string& message) {
    return Error("brick " + brickName(key) + ": " + message);
}

struct Summary {
    std::uint16_t minValue = 0xFFFF, maxValue = 0;
    std::size_t splitVoxels = 0;
    bool allSame = true;
};

// One pass without branches in the loop (so the compiler vectorises it): it runs on every
// brick written, and twice on every brick read back or served.
Summary summarize(const Brick& b) {
    Summary s;
    if (b.uniform) {
        s.minValue = s.maxValue = b.uniformValue;
        return s;
    }
    std::uint32_t lo = 0xFFFF, hi = 0;
    if (b.key.method == Method::Split) {
        if (b.split.empty()) return s;
        const SplitVoxel first = b.split.front();
        std::uint32_t differs = 0;
        std::size_t split = 0;
        for (const SplitVoxel& v : b.split) {
            lo = std::min<std::uint32_t>(lo, std::min(v.front, v.back));
            hi = std::max<std::uint32_t>(hi, std::max(v.front, v.back));
            split += v.front != v.back;
            differs |= std::uint32_t(v.front ^ first.front) | std::uint32_t(v.back ^ first.back) |
                       (v.plane ^ first.plane);
        }
        s.splitVoxels = split;
        s.allSame = differs == 0 && isPlainUniform(first);
    } else {
        for (std::uint16_t v : b.values) {
            lo = std::min<std::uint32_t>(lo, v);
            hi = std::max<std::uint32_t>(hi, v);
        }
        s.allSame = lo == hi;
    }
    s.minValue = std::uint16_t(lo);
    s.maxValue = std::uint16_t(hi);
    return s;
}

std::uint8_t percentOf(std::size_t part, std::size_t whole) {
    if (whole == 0 || part == 0) return 0;
    std::size_t p = (part * 100 + whole / 2) / whole;
    return std::uint8_t(std::clamp<std::size_t>(p, 1, 100)); // any split voxel shows as >= 1
}

void validateShape(const Brick& b) {
    const BrickKey& k = b.key;
    if (unsigned(k.method) >= unsigned(kMethodCount)) throw Error("brick with an unknown method");
    if (k.level >= kMaxLevels) throw brickError(k, "level out of range");
    if (!storedLevel(k.method, k.level))
        throw brickError(k, std::string(toString(k.method)) +
                                " level 0 is not stored (it is served from nearest level 0)");
    if (b.edge < 1 || b.edge > 255) throw brickError(k, "edge must be 1..255");
    if (b.apron != expectedApron(k.method))
        throw brickError(k, "apron must be " + std::to_string(expectedApron(k.method)) +
                                " for the " + toString(k.method) + " method");
    std::size_t n = b.voxelCount();
    if (b.uniform) {
        if (!b.split.empty() || !b.values.empty())
            throw brickError(k, "a uniform brick carries no voxel arrays");
    } else if (k.method == Method::Split) {
        if (b.split.size() != n || !b.values.empty())
            throw brickError(k, "split brick needs stride^3 split voxels and no values");
    } else if (b.values.size() != n || !b.split.empty()) {
        throw brickError(k, "brick needs stride^3 values and no split voxels");
    }
}

// Low-byte plane then high-byte plane: neighbouring voxels share high bytes, so LZO finds runs.
void putPlanes16(Bytes& out, const std::uint16_t* v, std::size_t n, std::size_t step) {
    std::size_t at = out.size();
    out.resize(at + 2 * n);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t x = v[i * step];
        out[at + i] = std::uint8_t(x);
        out[at + n + i] = std::uint8_t(x >> 8);
    }
}

} // namespace

Bytes packPayload(const Brick& b, BrickEncoding encoding, std::uint16_t base) {
    Bytes out;
    const std::size_t n = b.voxelCount();
    switch (encoding) {
    case BrickEncoding::Uniform: break;
    case BrickEncoding::Values8:
        out.resize(n);
        for (std::size_t i = 0; i < n; ++i) out[i] = std::uint8_t(b.values[i] - base);
        break;
    case BrickEncoding::Values16: putPlanes16(out, b.values.data(), n, 1); break;
    case BrickEncoding::Split8:
    case BrickEncoding::Split16: {
        const bool wide = encoding == BrickEncoding::Split16;
        std::vector<std::uint16_t> front(n), back;
        std::vector<std::uint32_t> planes;
        Bytes mask(maskBytes(n), 0);
        for (std::size_t i = 0; i < n; ++i) {
            const SplitVoxel& v = b.split[i];
            front[i] = std::uint16_t(v.front - (wide ? 0 : base));
            if (!isPlainUniform(v)) {
                mask[i / 8] = std::uint8_t(mask[i / 8] | (1u << (i % 8)));
                back.push_back(std::uint16_t(v.back - (wide ? 0 : base)));
                planes.push_back(v.plane);
            }
        }
        if (wide) {
            putPlanes16(out, front.data(), n, 1);
        } else {
            for (std::uint16_t f : front) out.push_back(std::uint8_t(f));
        }
        out.insert(out.end(), mask.begin(), mask.end());
        if (wide) {
            putPlanes16(out, back.data(), back.size(), 1);
        } else {
            for (std::uint16_t v : back) out.push_back(std::uint8_t(v));
        }
        // Plane words as four byte planes, high byte first: the octahedral normal's top bits
        // change slowly along a surface, its offset bits do not.
        const std::size_t s = planes.size(), at = out.size();
        out.resize(at + 4 * s);
        for (std::size_t i = 0; i < s; ++i)
            for (int byte = 0; byte < 4; ++byte)
                out[at + std::size_t(byte) * s + i] = std::uint8_t(planes[i] >> (24 - 8 * byte));
        break;
    }
    }
    return out;
}

EncodedBrick encodeBrick(const Brick& b) {
    validateShape(b);
    ensureLzo();
    const Summary s = summarize(b);
    const bool uniform = b.uniform || s.allSame;
    const bool narrow = s.maxValue - s.minValue < 256;
    EncodedBrick e;
    if (uniform)
        e.encoding = BrickEncoding::Uniform;
    else if (b.key.method == Method::Split)
        e.encoding = narrow ? BrickEncoding::Split8 : BrickEncoding::Split16;
    else
        e.encoding = narrow ? BrickEncoding::Values8 : BrickEncoding::Values16;
    const std::uint16_t base = s.minValue;
    Bytes payload = packPayload(b, e.encoding, base);

    BrickCodec codec = BrickCodec::None;
    Bytes compressed;
    if (!payload.empty()) {
        thread_local std::vector<lzo_align_t> work(
            (LZO1X_1_MEM_COMPRESS + sizeof(lzo_align_t) - 1) / sizeof(lzo_align_t));
        compressed.resize(payload.size() + payload.size() / 16 + 64 + 3);
        lzo_uint outLen = 0;
        int rc = lzo1x_1_compress(payload.data(), lzo_uint(payload.size()), compressed.data(),
                                  &outLen, work.data());
        if (rc != LZO_E_OK) throw brickError(b.key, "LZO compression failed");
        compressed.resize(outLen);
        if (outLen < payload.size()) codec = BrickCodec::Lzo1x1;
    }
    const Bytes& stored = codec == BrickCodec::Lzo1x1 ? compressed : payload;

    const std::size_t voxels = std::size_t(b.edge) * b.edge * b.edge; // core (apron 0 for split)
    e.node.flags = std::uint8_t(NodeInfo::kNodeExists | (uniform ? NodeInfo::kNodeUniform : 0));
    e.node.minValue = s.minValue;
    e.node.maxValue = s.maxValue;
    e.node.splitPercent = percentOf(s.splitVoxels, voxels);
    e.decodedBytes = std::uint32_t(payload.size());

    Bytes& r = e.record;
    r.assign(kBrickHeaderSize + stored.size(), 0);
    r[0] = kBrickMagic;
    r[1] = std::uint8_t(e.encoding);
    r[2] = std::uint8_t(codec);
    r[3] = uniform ? 1 : 0;
    r[4] = std::uint8_t(b.edge);
    r[5] = std::uint8_t(b.apron);
    r[6] = e.node.splitPercent;
    putBe64(&r[8], b.key.pack());
    putLe16(&r[16], s.minValue);
    putLe16(&r[18], s.maxValue);
    putLe16(&r[20], base);
    putLe32(&r[24], std::uint32_t(payload.size()));
    putLe32(&r[28], std::uint32_t(stored.size()));
    putLe32(&r[32], crc32Of(payload.data(), payload.size()));
    putLe32(&r[36], crc32Of(r.data(), 36));
    if (!stored.empty()) std::memcpy(r.data() + kBrickHeaderSize, stored.data(), stored.size());
    return e;
}

namespace {

void unpackPlanes16(const std::uint8_t* p, std::size_t n, std::uint16_t* out) {
    for (std::size_t i = 0; i < n; ++i) out[i] = std::uint16_t(p[i] | (p[n + i] << 8));
}

void unpackPayload(const Bytes& payload, BrickEncoding encoding, std::uint16_t base, Brick& b) {
    const std::size_t n = b.voxelCount();
    const std::uint8_t* p = payload.data();
    switch (encoding) {
    case BrickEncoding::Uniform: return;
    case BrickEncoding::Values8:
        if (base > 65535 - 255) throw FormatError("8-bit brick base out of range");
        b.values.resize(n);
        for (std::size_t i = 0; i < n; ++i) b.values[i] = std::uint16_t(base + p[i]);
        return;
    case BrickEncoding::Values16:
        b.values.resize(n);
        unpackPlanes16(p, n, b.values.data());
        return;
    case BrickEncoding::Split8:
    case BrickEncoding::Split16: {
        const bool wide = encoding == BrickEncoding::Split16;
        const std::size_t w = wide ? 2 : 1;
        if (!wide && base > 65535 - 255) throw FormatError("8-bit brick base out of range");
        const std::uint8_t* mask = p + n * w;
        std::size_t s = 0;
        for (std::size_t i = 0; i < maskBytes(n); ++i) s += std::size_t(__builtin_popcount(mask[i]));
        if (n % 8 != 0 && (mask[n / 8] >> (n % 8)) != 0)
            throw FormatError("split mask has bits past the last voxel");
        if (payload.size() != n * w + maskBytes(n) + s * (w + 4))
            throw FormatError("split payload size does not match its split mask");
        std::vector<std::uint16_t> front(n), back(s);
        if (wide) {
            unpackPlanes16(p, n, front.data());
        } else {
            for (std::size_t i = 0; i < n; ++i) front[i] = std::uint16_t(base + p[i]);
        }
        const std::uint8_t* bp = mask + maskBytes(n);
        if (wide) {
            unpackPlanes16(bp, s, back.data());
        } else {
            for (std::size_t i = 0; i < s; ++i) back[i] = std::uint16_t(base + bp[i]);
        }
        const std::uint8_t* pp = bp + s * w;
        b.split.resize(n);
        std::size_t j = 0;
        for (std::size_t i = 0; i < n; ++i) {
            SplitVoxel& v = b.split[i];
            v.front = v.back = front[i];
            if (mask[i / 8] & (1u << (i % 8))) {
                v.back = back[j];
                v.plane = (std::uint32_t(pp[j]) << 24) | (std::uint32_t(pp[s + j]) << 16) |
                          (std::uint32_t(pp[2 * s + j]) << 8) | std::uint32_t(pp[3 * s + j]);
                if (isPlainUniform(v)) throw FormatError("split mask marks a uniform voxel");
                ++j;
            }
        }
        return;
    }
    }
}

} // namespace

Brick decodeBrick(const std::uint8_t* data, std::size_t size, const BrickKey& key) {
    if (size < kBrickHeaderSize) throw FormatError("record shorter than a brick header");
    if (data[0] != kBrickMagic) throw FormatError("not a brick record (bad magic byte)");
    if (getLe32(data + 36) != crc32Of(data, 36)) throw FormatError("brick header checksum mismatch");
    if (getBe64(data + 8) != key.pack())
        throw FormatError("record holds brick " + brickName(BrickKey::unpack(getBe64(data + 8))));
    if (data[1] > 4 || data[2] > 1 || data[3] > 1 || data[7] != 0 || data[22] != 0 || data[23] != 0)
        throw FormatError("brick header has unknown field values");
    const auto encoding = BrickEncoding(data[1]);
    const auto codec = BrickCodec(data[2]);
    const bool uniform = data[3] != 0;
    const bool splitEncoding =
        encoding == BrickEncoding::Split8 || encoding == BrickEncoding::Split16;
    if (uniform != (encoding == BrickEncoding::Uniform))
        throw FormatError("brick uniform flag disagrees with its encoding");
    if (!uniform && splitEncoding != (key.method == Method::Split))
        throw FormatError("brick encoding does not fit its method");

    Brick b;
    b.key = key;
    b.edge = data[4];
    b.apron = data[5];
    if (b.edge < 1 || b.apron != expectedApron(key.method))
        throw FormatError("brick edge or apron wrong for its method");
    b.minValue = getLe16(data + 16);
    b.maxValue = getLe16(data + 18);
    const std::uint16_t base = getLe16(data + 20);
    const std::uint8_t splitPercent = data[6];
    const std::uint32_t decoded = getLe32(data + 24), stored = getLe32(data + 28);
    if (stored != size - kBrickHeaderSize) throw FormatError("brick record length mismatch");
    const std::size_t n = b.voxelCount();

    if (uniform) {
        if (decoded != 0 || stored != 0 || b.minValue != base || b.maxValue != base ||
            splitPercent != 0 || getLe32(data + 32) != crc32Of(nullptr, 0))
            throw FormatError("uniform brick header is inconsistent");
        b.uniform = true;
        b.uniformValue = base;
        return b;
    }
    const std::size_t w = (encoding == BrickEncoding::Values16 || encoding == BrickEncoding::Split16) ? 2 : 1;
    const std::size_t lo = splitEncoding ? n * w + maskBytes(n) : n * w;
    const std::size_t hi = splitEncoding ? lo + n * (w + 4) : lo;
    if (decoded < lo || decoded > hi) throw FormatError("brick decoded size impossible for its shape");

    Bytes payload(decoded);
    if (codec == BrickCodec::None) {
        if (stored != decoded) throw FormatError("uncompressed brick length mismatch");
        std::memcpy(payload.data(), data + kBrickHeaderSize, decoded);
    } else {
        ensureLzo();
        lzo_uint outLen = decoded;
        int rc = lzo1x_decompress_safe(data + kBrickHeaderSize, stored, payload.data(), &outLen,
                                       nullptr);
        if (rc != LZO_E_OK || outLen != decoded)
            throw FormatError("LZO payload does not decode (lzo error " + std::to_string(rc) + ")");
    }
    if (getLe32(data + 32) != crc32Of(payload.data(), payload.size()))
        throw FormatError("payload CRC mismatch");
    unpackPayload(payload, encoding, base, b);

    // The header's summary must be what the voxels say (an encoder bug shows up here too).
    const Summary s = summarize(b);
    const std::size_t voxels = std::size_t(b.edge) * b.edge * b.edge;
    if (s.minValue != b.minValue || s.maxValue != b.maxValue || s.minValue != base ||
        percentOf(s.splitVoxels, voxels) != splitPercent || s.allSame)
        throw FormatError("brick header summary disagrees with its voxels");
    return b;
}

NodeInfo nodeInfoOf(const Brick& b) {
    const Summary s = summarize(b);
    NodeInfo n;
    n.flags = std::uint8_t(NodeInfo::kNodeExists | (b.uniform ? NodeInfo::kNodeUniform : 0));
    n.minValue = s.minValue;
    n.maxValue = s.maxValue;
    n.splitPercent = percentOf(s.splitVoxels, std::size_t(b.edge) * b.edge * b.edge);
    return n;
}

Brick splitFromNearest(const Brick& nearest) {
    Brick b;
    b.key = nearest.key;
    b.key.method = Method::Split;
    b.edge = nearest.edge;
    b.apron = 0;
    b.uniform = nearest.uniform;
    b.uniformValue = nearest.uniformValue;
    b.minValue = nearest.minValue;
    b.maxValue = nearest.maxValue;
    b.split.reserve(nearest.values.size());
    for (std::uint16_t v : nearest.values) b.split.push_back(makeUniformVoxel(v));
    return b;
}

} // namespace svr::store
