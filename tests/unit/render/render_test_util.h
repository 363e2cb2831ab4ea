// Helpers shared by the render tests: small volumes, views, and a frame prepared from the
// public pieces (TF, cut, bricks) for tests that fire single rays at the core.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "memory_provider.h"
#include "test_views.h"
#include "render/cut.h"
#include "render/ray_caster.h"
#include "render/renderer.h"

namespace svr::test {

inline VolumeInfo scalarInfo(int nx, int ny, int nz, Vec3 spacing = Vec3(1.f)) {
    VolumeInfo v;
    v.dims = {nx, ny, nz};
    v.spacing = {spacing.x, spacing.y, spacing.z};
    v.storedBits = 8;
    return v;
}

// A TF with one colour per value range and the same opacity everywhere (alpha per voxel).
inline TransferFunctionSpec constantOpacity(float alpha) {
    TransferFunctionSpec s;
    s.colors = {ColorPoint{0, 1.f, 0.f, 0.f}, ColorPoint{255, 0.f, 0.f, 1.f}};
    s.opacities = {OpacityPoint{0, alpha}, OpacityPoint{255, alpha}};
    return s;
}

// Everything a RenderFrame points into, kept alive together.
struct PreparedFrame {
    TransferFunction tf;
    Cut cut;
    std::vector<BrickPtr> bricks;
    std::vector<const SplitVoxel*> split;
    std::vector<const std::uint16_t*> values;
    RenderFrame frame;
};

inline std::unique_ptr<PreparedFrame> prepare(MemoryProvider& p, const View& view,
                                              BrickAvailable available = {}) {
    auto f = std::make_unique<PreparedFrame>();
    const LevelGeometry& g = p.geometry();
    ValueRange range = storedValueRange(p, view.method);
    f->tf = TransferFunction(view.transferFunction, p.volume(), range.lo, range.hi);
    Camera camera = Camera::make(view.camera, view.width, view.height);
    CutParams params;
    params.method = view.method;
    params.tolerance = view.tolerance;
    params.clip = Box{Vec3(-kInfinity), Vec3(kInfinity)};
    params.available = available;
    f->cut = buildCut(p, f->tf, camera, params);
    for (const BrickKey& k : f->cut.slots) {
        f->bricks.push_back(p.brick(k));
        f->split.push_back(f->bricks.back()->split.data());
        f->values.push_back(f->bricks.back()->values.data());
    }
    RenderFrame& fr = f->frame;
    fr.camera = camera;
    fr.tf = f->tf.view();
    fr.lighting = view.lighting;
    fr.method = view.method;
    fr.nodes = f->cut.nodes.data();
    fr.nodeCount = int(f->cut.nodes.size());
    fr.splitBricks = f->split.data();
    fr.valueBricks = f->values.data();
    fr.brickEdge = g.brickEdge;
    fr.apron = view.method == Method::Linear ? 1 : 0;
    const VolumeInfo& vi = p.volume();
    Vec3 s(float(vi.spacing[0]), float(vi.spacing[1]), float(vi.spacing[2]));
    fr.invSpacing = Vec3(1.f) / s;
    fr.minSpacing = minComponent(s);
    return f;
}

inline float expectedAlpha(float alphaPerVoxel, float unitMm, float lengthMm) {
    float sigma = sigmaFromOpacity(alphaPerVoxel, unitMm);
    return 1.f - std::exp(-sigma * lengthMm);
}

} // namespace svr::test
