// The "ct" phantom: a CT-like head, 8-bit stored with HU = 16 * stored - 1024. Air, a soft-tissue
// body, an ellipsoidal skull, brain, ventricles, a low-contrast lesion, a dense calcification and
// an air sinus, with partial-volume values at every interface and +-3 stored units of
// deterministic noise (below the split threshold of 10, so materials separate and noise does not).
//
// Interfaces: each layer is an ellipsoid painted over what lies beneath with its coverage of the
// voxel, estimated from the first-order distance to its surface (exact box-filter coverage for
// an axis-aligned plane, a linear ramp of width |n|_1 otherwise). Only voxels within a voxel of
// a surface are evaluated; the rest of each row is filled from the row's analytic intervals.
#include <algorithm>
#include <cmath>

#include "core/target_clones.h"
#include "phantoms/noise.h"
#include "phantoms/scene_phantom.h"

namespace svr::phantoms {

namespace {

constexpr float kNoise = 3.0f;

// dst[x] = clamp(rint(row[x] + noise(x)), 0, 255): lrintf's round-half-even done with the
// 1.5 * 2^23 trick (exact for |v| < 2^22; v stays within -3 .. 258), so that the loop, the
// phantom's hottest, vectorises instead of calling libm per voxel. Same values, bit for bit.
SVR_AVX2_CLONES
void addNoiseAndRound(const float* __restrict row, std::int64_t w, std::uint32_t key,
                      std::uint16_t* __restrict dst) {
    const float magic = 12582912.f;
    for (std::int64_t x = 0; x < w; ++x) {
        const float v = row[x] + triangularNoise(voxelHash(key, x), kNoise);
        const float r = (v + magic) - magic;
        dst[x] = std::uint16_t(r < 0.f ? 0.f : (r > 255.f ? 255.f : r));
    }
}

struct Layer {
    const char* name;
    Solid shape;   // an ellipsoid
    float value;   // stored units
    double margin; // |g| beyond which coverage is 0 or 1 (g = |local / semi| - 1)
};

class CtPhantom : public Phantom {
public:
    CtPhantom(VolumeInfo info, std::uint64_t seed, std::vector<Layer> layers)
        : Phantom("ct", std::move(info), seed), mLayers(std::move(layers)) {}

    void renderSlice(std::int64_t z, std::uint16_t* out) const override {
        const std::int64_t w = mInfo.dims[0], h = mInfo.dims[1];
        std::vector<float> row(static_cast<std::size_t>(w));
        const double zc = double(z) + 0.5;
        for (std::int64_t y = 0; y < h; ++y) {
            std::fill(row.begin(), row.end(), 0.f);
            const double yc = double(y) + 0.5;
            for (const Layer& layer : mLayers)
                paintRow(layer, yc, zc, row.data(), w);
            addNoiseAndRound(row.data(), w, rowHash(seed(), y, z), out + y * w);
        }
    }

    float truthAt(Vec3 p) const override {
        float v = 0.f;
        for (const Layer& layer : mLayers)
            if (contains(layer.shape, {p.x, p.y, p.z})) v = layer.value;
        return v;
    }

    float noiseAmplitude() const override { return kNoise; }

private:
    static void paintRow(const Layer& layer, double yc, double zc, float* row, std::int64_t w) {
        const Solid& s = layer.shape;
        if (yc < s.boxLo.y || yc > s.boxHi.y || zc < s.boxLo.z || zc > s.boxHi.z) return;
        D3 a, b;
        rowLine(s, yc, zc, a, b);
        const D3 ie = {1 / (s.size.x * s.size.x), 1 / (s.size.y * s.size.y),
                       1 / (s.size.z * s.size.z)};
        const double qa = dot(b * b, ie), qb = 2 * dot(a * b, ie), qc = dot(a * a, ie);
        const double k = layer.margin;
        Runs outer, inner;
        toRuns(quadraticBelowZero(qa, qb, qc - (1 + k) * (1 + k)), w, outer);
        if (!outer.count) return;
        if (k < 1) toRuns(quadraticBelowZero(qa, qb, qc - (1 - k) * (1 - k)), w, inner);
        std::int64_t i0 = outer.end[0], i1 = outer.end[0]; // the solid core, empty by default
        if (inner.count) {
            i0 = inner.begin[0];
            i1 = inner.end[0];
            std::fill(row + i0, row + i1, layer.value);
        }
        auto blend = [&](std::int64_t x) {
            float alpha = coverage(s, a + b * (double(x) + 0.5), ie);
            row[x] += alpha * (layer.value - row[x]);
        };
        for (std::int64_t x = outer.begin[0]; x < i0; ++x)
            blend(x);
        for (std::int64_t x = i1; x < outer.end[0]; ++x)
            blend(x);
    }

    // Fraction of the voxel around local point l inside the ellipsoid.
    static float coverage(const Solid& s, D3 l, D3 ie) {
        D3 q = {l.x / s.size.x, l.y / s.size.y, l.z / s.size.z};
        double r = std::sqrt(dot(q, q));
        D3 gl = l * ie; // gradient of |q|^2 / 2 in local coordinates
        double gn = std::sqrt(dot(gl, gl));
        if (r == 0 || gn == 0) return 1.f;
        double dist = (r - 1) * r / gn; // first-order distance to the surface, in voxels
        // The normal in the volume frame: rot^T * gl / gn.
        double width = 0;
        for (int j = 0; j < 3; ++j)
            width += std::fabs(s.rot[0][j] * gl.x + s.rot[1][j] * gl.y + s.rot[2][j] * gl.z);
        width /= gn;
        return float(std::clamp(0.5 - dist / width, 0.0, 1.0));
    }

    std::vector<Layer> mLayers;
};

} // namespace

PhantomPtr makeCtPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed) {
    Layout L(dims);
    const D3 size{L.w, L.h, L.d};
    auto layer = [](const char* name, const Solid& s, float value) {
        double minSemi = std::min({s.size.x, s.size.y, s.size.z});
        // |d| >= |g| * minSemi, and coverage is 0 or 1 once |d| > sqrt(3)/2.
        return Layer{name, s, value, 0.9 / std::max(minSemi, 1e-9)};
    };
    // Ellipsoids sized per axis (the head fills any grid) and spheres sized in voxels.
    auto ellipsoid = [&](const char* name, D3 c, D3 semi, const Rot& rot, float value) {
        return layer(name, makeEllipsoid(L.at(c.x, c.y, c.z), semi * size, rot, 0), value);
    };
    auto sphere = [&](const char* name, D3 c, double radius, float value) {
        return layer(name, makeSphere(L.at(c.x, c.y, c.z), radius * L.s, 0), value);
    };
    const Rot id = identityRot();
    // Stored values; HU = 16 * value - 1024.
    std::vector<Layer> layers = {
        ellipsoid("body", {0.5, 0.5, 0.5}, {0.40, 0.46, 0.47}, id, 62),    // -32 HU soft tissue
        ellipsoid("skull", {0.5, 0.5, 0.53}, {0.36, 0.42, 0.40}, id, 140), // 1216 HU bone
        ellipsoid("brain", {0.5, 0.5, 0.54}, {0.33, 0.39, 0.37}, id, 70),  // 96 HU
        ellipsoid("ventricle left", {0.44, 0.52, 0.58}, {0.04, 0.12, 0.05}, eulerRot(0, 0, 8), 64),
        ellipsoid("ventricle right", {0.56, 0.52, 0.58}, {0.04, 0.12, 0.05}, eulerRot(0, 0, -8),
                  64),                                          // 0 HU fluid
        sphere("lesion", {0.40, 0.64, 0.45}, 0.05, 76),         // low contrast, 192 HU
        sphere("calcification", {0.62, 0.40, 0.66}, 0.04, 210), // 2336 HU
        ellipsoid("sinus", {0.5, 0.16, 0.30}, {0.10, 0.05, 0.06}, eulerRot(20, 0, 0), 0), // air
    };

    VolumeInfo info;
    info.dims = dims;
    info.sourceType = VoxelType::UInt8;
    info.kind = VolumeKind::Scalar;
    info.storedBits = 8;
    info.mapping.slope = 16;
    info.mapping.intercept = -1024;
    info.mapping.unit = "HU";
    info.name = "ct";
    return std::make_unique<CtPhantom>(std::move(info), seed, std::move(layers));
}

} // namespace svr::phantoms
