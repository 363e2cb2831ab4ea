// Lighting for the core: a headlight Blinn-Phong model and front-to-back accumulation of
// constant segments, integrated exactly (alpha = 1 - exp(-sigma dt), colour weighted the same).
#pragma once

#include <cmath>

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

// nl^shininess. On the GPU the hardware approximation (__powf, ~2 ulp) when the build asks for
// it (SVR_CUDA_FAST_POW): the colour differs from the CPU's by far less than 1/255.
SVR_HOSTDEV inline float specularPower(float nl, float shininess) {
#if SVR_ON_DEVICE && defined(SVR_CUDA_FAST_POW)
    return __powf(nl, shininess);
#else
    return powf(nl, shininess);
#endif
}

// Headlight: the light sits at the eye, so L = V = -dir and the half vector is L itself.
// `normal` must already face the viewer (dot(normal, dir) <= 0).
SVR_HOSTDEV inline Vec3 shade(const TfEntry& e, Vec3 normal, Vec3 dir, const Lighting& l) {
    float nl = fmaxf(0.f, -dot(normal, dir));
    float spec = nl > 0.f ? l.specular * specularPower(nl, l.shininess) : 0.f;
    float k = l.ambient + l.diffuse * nl;
    return Vec3(e.r * k + spec, e.g * k + spec, e.b * k + spec);
}

// Unshaded (uniform voxels, degenerate gradients): the colour weighted with the ambient term.
SVR_HOSTDEV inline Vec3 ambientOnly(const TfEntry& e, const Lighting& l) {
    return Vec3(e.r, e.g, e.b) * l.ambient;
}

// The normal turned towards the viewer.
SVR_HOSTDEV inline Vec3 faceViewer(Vec3 n, Vec3 dir) { return dot(n, dir) > 0.f ? -n : n; }

// Front-to-back accumulation of premultiplied colour.
struct Accumulator {
    Rgba c;
    SVR_HOSTDEV void add(Vec3 color, float sigma, float dt) {
        if (!(sigma > 0.f) || !(dt > 0.f)) return;
        float alpha = -expm1f(-sigma * dt); // 1 - exp(-sigma dt), accurate for small products
        float w = (1.f - c.a) * alpha;
        c.r += w * color.x;
        c.g += w * color.y;
        c.b += w * color.z;
        c.a += w;
    }
};

} // namespace svr
