// The split voxel: two constant values separated by a feature plane. This header defines its
// 8-byte encoding, used on disk (inside LZO payloads) and in the GPU brick pool alike.
//
//   byte   0    1    2    3    4    5    6    7
//        +---------+---------+-------------------+
//        |  front  |  back   |   plane (uint32)  |     all little-endian
//        +---------+---------+-------------------+
//   plane bits  31........21  20........10  9.........0
//               oct u (11)    oct v (11)    offset (10)
//
// front (F) and back (B) are stored values (volume_info.h). A voxel with F == B is uniform and
// its plane is 0. For a split voxel the plane is { p : dot(n, p - c) = d } in the voxel's own
// units (side 1, centre c, index space of its level); n is a unit normal pointing from the B
// side to the F side, encoded octahedrally (u, v in [-1, 1], 11 bits each); d is in
// [-sqrt(3)/2, sqrt(3)/2], 10 bits. The precision is set by measured error: 11-bit octahedral
// normals are within 0.15 degree, the 10-bit offset within 0.0009 voxel (split_voxel_test.cpp).
#pragma once

#include <cstdint>

#include "core/hostdev.h"
#include "core/vec.h"

namespace svr {

constexpr float kSplitOffsetRange = 0.8660254037844386f; // sqrt(3) / 2
constexpr int kOctBits = 11;
constexpr int kOffsetBits = 10;

struct SplitVoxel {
    std::uint16_t front = 0;
    std::uint16_t back = 0;
    std::uint32_t plane = 0;

    SVR_HOSTDEV bool uniform() const { return front == back; }
};
static_assert(sizeof(SplitVoxel) == 8, "SplitVoxel must stay 8 bytes");

SVR_HOSTDEV inline float signNotZero(float v) { return v >= 0.f ? 1.f : -1.f; }

SVR_HOSTDEV inline std::uint32_t quantizeSigned(float v, int bits) {
    const float top = float((1u << bits) - 1);
    float q = (clampf(v, -1.f, 1.f) * 0.5f + 0.5f) * top + 0.5f;
    return std::uint32_t(q);
}

SVR_HOSTDEV inline float dequantizeSigned(std::uint32_t q, int bits) {
    const float scale = 2.f / float((1u << bits) - 1); // a constant once inlined: no division
    return float(q) * scale - 1.f;
}

// A unit normal's octahedral coordinates (u, v in [-1, 1]), each quantised to `bits`.
SVR_HOSTDEV inline void encodeOctahedral(Vec3 n, int bits, std::uint32_t& qu, std::uint32_t& qv) {
    float l1 = fabsf(n.x) + fabsf(n.y) + fabsf(n.z);
    float u = n.x / l1, v = n.y / l1;
    if (n.z < 0.f) {
        float ou = (1.f - fabsf(v)) * signNotZero(u);
        float ov = (1.f - fabsf(u)) * signNotZero(v);
        u = ou;
        v = ov;
    }
    qu = quantizeSigned(u, bits);
    qv = quantizeSigned(v, bits);
}

// The decoded normal's direction, not yet of unit length (|n|_1 = 1).
SVR_HOSTDEV inline Vec3 decodeOctahedralDirection(std::uint32_t qu, std::uint32_t qv, int bits) {
    float u = dequantizeSigned(qu, bits);
    float v = dequantizeSigned(qv, bits);
    Vec3 n(u, v, 1.f - fabsf(u) - fabsf(v));
    if (n.z < 0.f) {
        float ox = (1.f - fabsf(n.y)) * signNotZero(n.x);
        float oy = (1.f - fabsf(n.x)) * signNotZero(n.y);
        n.x = ox;
        n.y = oy;
    }
    return n;
}

SVR_HOSTDEV inline Vec3 decodeOctahedral(std::uint32_t qu, std::uint32_t qv, int bits) {
    return normalize(decodeOctahedralDirection(qu, qv, bits));
}

// Packs a unit normal and an offset into the 32-bit plane word.
SVR_HOSTDEV inline std::uint32_t encodePlane(Vec3 n, float d) {
    if (!(fabsf(n.x) + fabsf(n.y) + fabsf(n.z) > 0.f)) return 0;
    std::uint32_t qu, qv;
    encodeOctahedral(n, kOctBits, qu, qv);
    std::uint32_t qd = quantizeSigned(d / kSplitOffsetRange, kOffsetBits);
    return (qu << (kOctBits + kOffsetBits)) | (qv << kOffsetBits) | qd;
}

// The plane's normal, and its direction only (decodeOctahedralDirection) for a caller that
// scales it anyway.
SVR_HOSTDEV inline Vec3 decodePlaneDirection(std::uint32_t plane) {
    return decodeOctahedralDirection((plane >> (kOctBits + kOffsetBits)) & ((1u << kOctBits) - 1),
                                     (plane >> kOffsetBits) & ((1u << kOctBits) - 1), kOctBits);
}

SVR_HOSTDEV inline Vec3 decodePlaneNormal(std::uint32_t plane) {
    return normalize(decodePlaneDirection(plane));
}

// A uniform voxel has no plane; its word may carry a shading normal instead (the store's
// uniform_normals.h), with the whole word for it: 16-bit octahedral u and v, within 0.004
// degree. 0 means "no normal"; the one normal that would encode as 0, -z, takes the word's
// other code for -z, all ones.
SVR_HOSTDEV inline std::uint32_t encodeUniformNormal(Vec3 n) {
    if (!(fabsf(n.x) + fabsf(n.y) + fabsf(n.z) > 0.f)) return 0;
    std::uint32_t qu, qv;
    encodeOctahedral(n, 16, qu, qv);
    const std::uint32_t word = (qu << 16) | qv;
    return word == 0u ? 0xffffffffu : word;
}

SVR_HOSTDEV inline Vec3 decodeUniformDirection(std::uint32_t word) {
    return decodeOctahedralDirection(word >> 16, word & 0xffffu, 16);
}

SVR_HOSTDEV inline Vec3 decodeUniformNormal(std::uint32_t word) {
    return normalize(decodeUniformDirection(word));
}

SVR_HOSTDEV inline float decodePlaneOffset(std::uint32_t plane) {
    return dequantizeSigned(plane & ((1u << kOffsetBits) - 1), kOffsetBits) * kSplitOffsetRange;
}

SVR_HOSTDEV inline SplitVoxel makeUniformVoxel(std::uint16_t value) {
    SplitVoxel v;
    v.front = v.back = value;
    return v;
}

SVR_HOSTDEV inline SplitVoxel makeSplitVoxel(std::uint16_t front, std::uint16_t back, Vec3 n, float d) {
    SplitVoxel v;
    v.front = front;
    v.back = back;
    v.plane = front == back ? 0u : encodePlane(n, d);
    return v;
}

} // namespace svr
