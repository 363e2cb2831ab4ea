// Lighting for the core: a headlight Blinn-Phong model and front-to-back accumulation of
// constant segments, integrated exactly (alpha = 1 - exp(-sigma dt), colour weighted the same).
#pragma once

#include <cmath>
#include <cstdint>

#include "core/hostdev.h"
#include "core/vec.h"
#include "render/geometry.h"
#include "render/transfer_function.h"

namespace svr {

struct Lighting {
    float ambient = 0.35f;
    float diffuse = 0.65f;
    float specular = 0.25f;
    float shininess = 32.f;
};

// nl^shininess. On the host an integer exponent (the usual case) by repeated squaring, far
// cheaper than powf and within 1e-6 of it; otherwise powf. On the GPU powf, or the hardware
// approximation (__powf, ~2 ulp) when the build asks for it (SVR_CUDA_FAST_POW): the loop would
// cost the kernel registers, and the results differ by far less than 1/255.
SVR_HOSTDEV inline float specularPower(float nl, float shininess) {
#if !SVR_ON_DEVICE
    if (shininess >= 0.f && shininess <= 1024.f && float(int(shininess)) == shininess) {
        float result = 1.f, base = nl;
        for (int n = int(shininess); n > 0; n >>= 1) {
            if (n & 1) result *= base;
            base *= base;
        }
        return result;
    }
#endif
#if SVR_ON_DEVICE && defined(SVR_CUDA_FAST_POW)
    return __powf(nl, shininess);
#else
    return powf(nl, shininess);
#endif
}

// Headlight: the light sits at the eye, so L = V = -dir and the half vector is L itself. The
// terms depend on the normal only, so the two materials of a split voxel share them.
// `normal` must already face the viewer (dot(normal, dir) <= 0).
struct LightTerms {
    float k;    // ambient + diffuse * n.l, scales the material colour
    float spec; // specular, added to every channel
};

// specular * nl^shininess at nl = i / (size - 1), i = 0 .. size - 1, read linearly
// interpolated instead of raising to the power (the CPU backend builds one per frame, fine
// enough that it stays within 2e-5 of the power; null: the power).
struct SpecularTable {
    const float* values = nullptr;
    int size = 0;
};

// The terms for n.l = `nl`.
SVR_HOSTDEV inline LightTerms lightTermsFor(float nl, const Lighting& l, SpecularTable table = {}) {
    nl = nl > 0.f ? nl : 0.f; // fmaxf(0, nl), NaN to 0 included
    float spec;
    if (table.values) {
        const float x = (nl < 1.f ? nl : 1.f) * float(table.size - 1); // n.l may round past 1
        int i = int(x);
        i = i < table.size - 2 ? i : table.size - 2;
        spec = table.values[i] + (table.values[i + 1] - table.values[i]) * (x - float(i));
    } else {
        spec = nl > 0.f ? l.specular * specularPower(nl, l.shininess) : 0.f;
    }
    return LightTerms{l.ambient + l.diffuse * nl, spec};
}

SVR_HOSTDEV inline LightTerms lightTerms(Vec3 normal, Vec3 dir, const Lighting& l) {
    return lightTermsFor(-dot(normal, dir), l);
}

// The terms for a surface whose normal lies along `n` (any length, either way round): those of
// the unit normal turned to the viewer, without forming it, n.l = |n.dir| / |n|. A zero `n`
// gets the ambient term only.
SVR_HOSTDEV inline LightTerms lightTermsAlong(Vec3 n, Vec3 dir, const Lighting& l,
                                              SpecularTable table = {}) {
    return lightTermsFor(fabsf(dot(n, dir)) / length(n), l, table);
}

SVR_HOSTDEV inline Vec3 shade(const TfEntry& e, LightTerms t) {
    return Vec3(e.r * t.k + t.spec, e.g * t.k + t.spec, e.b * t.k + t.spec);
}

SVR_HOSTDEV inline Vec3 shade(const TfEntry& e, Vec3 normal, Vec3 dir, const Lighting& l) {
    return shade(e, lightTerms(normal, dir, l));
}

// Unshaded (uniform voxels, degenerate gradients): the colour weighted with the ambient term.
SVR_HOSTDEV inline Vec3 ambientOnly(const TfEntry& e, const Lighting& l) {
    return Vec3(e.r, e.g, e.b) * l.ambient;
}

// The normal turned towards the viewer.
SVR_HOSTDEV inline Vec3 faceViewer(Vec3 n, Vec3 dir) { return dot(n, dir) > 0.f ? -n : n; }

// 1 - exp(-x) for x >= 0, accurate for small x as expm1f is (a series below 1/4, relative
// error under 1e-7) and cheaper: expf is far quicker than expm1f on the host.
SVR_HOSTDEV inline float absorbed(float x) {
    if (x < 0.25f)
        return x * (1.f - x * (0.5f - x * (1.f / 6.f - x * (1.f / 24.f - x * (1.f / 120.f -
                                                                            x * (1.f / 720.f))))));
    return 1.f - expf(-x);
}

// How the samples along a ray make a pixel: composited front to back, or the largest visible
// value (maximum intensity projection) drawn with its transfer-function colour and opacity.
enum class BlendMode : std::uint8_t { Composite, Maximum };

// Front-to-back accumulation of premultiplied colour; for BlendMode::Maximum the largest value
// whose extinction is not zero instead.
struct Accumulator {
    Rgba c;
    float maxValue = -1.f; // stored values are >= 0: below, none seen yet
    SVR_HOSTDEV void take(float value, float sigma, float dt) {
        if (sigma > 0.f && dt > 0.f && value > maxValue) maxValue = value;
    }
    SVR_HOSTDEV void add(Vec3 color, float sigma, float dt) {
        if (!(sigma > 0.f) || !(dt > 0.f)) return;
        float alpha = absorbed(sigma * dt);
        float w = (1.f - c.a) * alpha;
        c.r += w * color.x;
        c.g += w * color.y;
        c.b += w * color.z;
        c.a += w;
    }
};

} // namespace svr
