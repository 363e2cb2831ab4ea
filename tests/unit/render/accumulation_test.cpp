// Analytic images: a uniform block gives alpha = 1 - exp(-sigma L) to float precision; split
// voxels give the exact colour split, the right material for rays parallel to the plane, and
// one material when t_plane lies outside the voxel; a uniform voxel is lit by the gradient
// normal its plane word carries, ambient without one; maximum intensity projection takes the
// largest visible value, of a split voxel the sides the ray crosses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "render/cpu_renderer.h"
#include "render_test_util.h"

namespace svr {
namespace {

using test::MemoryProvider;
using test::MemoryVolume;

// Split planes as sharp steps unless `splitEdge` says otherwise (RenderOptions::splitEdgeWidth):
// the exact segments of the step are what most cases here check.
RenderResult renderFloat(MemoryProvider& p, const View& v, float splitEdge = 0.f) {
    CpuRenderer r(2);
    RenderOptions o;
    o.floatImage = true;
    o.splitEdgeWidth = splitEdge;
    return r.render(p, v, o);
}

TEST(Accumulation, UniformBlockAlphaIsExact) {
    Vec3 spacing(2.f, 1.f, 0.5f);
    for (bool uniformBricks : {true, false}) {
        MemoryVolume mv;
        mv.info = test::scalarInfo(8, 4, 4, spacing);
        mv.brickEdge = 4;
        mv.value = [uniformBricks](int i, int, int) {
            return std::uint16_t(uniformBricks ? 100 : 100 + i % 2);
        };
        MemoryProvider p(mv);
        for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
            View v = test::orthographicView(Vec3(-10.f, 2.f, 1.f), Vec3(0.f, 2.f, 1.f), Vec3(0, 0, 1), 0.5f, 4, 4);
            v.transferFunction = test::constantOpacity(0.05f);
            v.method = m;
            v.tolerance = 0.f;
            RenderResult r = renderFloat(p, v);
            float expect = test::expectedAlpha(0.05f, 0.5f, 16.f); // 8 voxels of 2 mm
            for (int i = 0; i < 16; ++i)
                EXPECT_NEAR(r.image.rgbaF[std::size_t(4 * i + 3)], expect, 2e-6f) << toString(m);
            // Along y: 4 voxels of 1 mm.
            v = test::orthographicView(Vec3(8.f, -5.f, 1.f), Vec3(8.f, 0.f, 1.f), Vec3(0, 0, 1), 0.5f, 4, 4);
            v.transferFunction = test::constantOpacity(0.05f);
            v.method = m;
            v.tolerance = 0.f;
            r = renderFloat(p, v);
            expect = test::expectedAlpha(0.05f, 0.5f, 4.f);
            for (int i = 0; i < 16; ++i)
                EXPECT_NEAR(r.image.rgbaF[std::size_t(4 * i + 3)], expect, 2e-6f);
        }
    }
}

// Two materials: B = 50 (red, opacity 0.05 per voxel), F = 200 (blue, 0.1).
TransferFunctionSpec twoMaterials() {
    TransferFunctionSpec s;
    s.colors = {ColorPoint{50, 1, 0, 0}, ColorPoint{200, 0, 0, 1}};
    s.opacities = {OpacityPoint{50, 0.05f}, OpacityPoint{200, 0.1f}};
    return s;
}

MemoryProvider splitRow(Vec3 normal, float offset) {
    MemoryVolume mv;
    mv.info = test::scalarInfo(8, 4, 4);
    mv.brickEdge = 4;
    mv.value = [](int, int, int) { return std::uint16_t(50); };
    mv.splitOverride = [normal, offset](int level, int, int, int, SplitVoxel& out) {
        if (level != 0) return false;
        out = makeSplitVoxel(200, 50, normal, offset);
        return true;
    };
    return MemoryProvider(mv);
}

struct Material {
    Vec3 color;
    float sigma;
};

// The expected premultiplied colour of a sequence of constant segments.
Rgba compose(const std::vector<std::pair<Material, float>>& segments) {
    double r = 0, g = 0, b = 0, a = 0;
    for (const auto& [m, dt] : segments) {
        double alpha = 1.0 - std::exp(-double(m.sigma) * dt);
        double w = (1.0 - a) * alpha;
        r += w * m.color.x;
        g += w * m.color.y;
        b += w * m.color.z;
        a += w;
    }
    return Rgba{float(r), float(g), float(b), float(a)};
}

void expectPixel(const RenderResult& r, int pixel, Rgba e, float tol = 2e-5f) {
    const float* p = &r.image.rgbaF[std::size_t(4 * pixel)];
    EXPECT_NEAR(p[0], e.r, tol);
    EXPECT_NEAR(p[1], e.g, tol);
    EXPECT_NEAR(p[2], e.b, tol);
    EXPECT_NEAR(p[3], e.a, tol);
}

TEST(Accumulation, PlanarInterfaceGivesTheExactColourSplit) {
    // Plane x = centre + 0.2 in every voxel, F (blue) on the +x side.
    MemoryProvider p = splitRow(Vec3(1, 0, 0), 0.2f);
    Lighting l;
    float k = l.ambient + l.diffuse; // the plane faces the ray: n.l = 1
    float sigB = sigmaFromOpacity(0.05f, 1.f), sigF = sigmaFromOpacity(0.1f, 1.f);
    Material red{Vec3(k + l.specular, l.specular, l.specular), sigB};
    Material blue{Vec3(l.specular, l.specular, k + l.specular), sigF};
    for (bool forward : {true, false}) {
        View v = forward ? test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2)
                         : test::orthographicView(Vec3(20, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
        v.transferFunction = twoMaterials();
        v.tolerance = 0.f;
        RenderResult r = renderFloat(p, v);
        // The offset as the 10-bit codec stores it (within 0.0009 voxel of 0.2).
        float d = decodePlaneOffset(encodePlane(Vec3(1, 0, 0), 0.2f));
        EXPECT_NEAR(d, 0.2f, 1e-3f);
        std::vector<std::pair<Material, float>> segs;
        for (int i = 0; i < 8; ++i) {
            // n.d > 0 (forward): B first for 0.7, then F for 0.3; backward: F 0.3, then B 0.7.
            if (forward) {
                segs.push_back({red, 0.5f + d});
                segs.push_back({blue, 0.5f - d});
            } else {
                segs.push_back({blue, 0.5f - d});
                segs.push_back({red, 0.5f + d});
            }
        }
        Rgba e = compose(segs);
        // The 11-bit octahedral normal tilts the plane by up to 5e-4 across a voxel: 2e-4.
        for (int px = 0; px < 4; ++px) expectPixel(r, px, e, 2e-4f);
    }
}

// The edge band: with splitEdgeWidth 0.4 the plane x = centre + 0.2 becomes a band 0.4 voxel
// wide around it, drawn with the transfer function at its middle value (125, half way between
// B = 50 and F = 200: purple, opacity 0.075), the sides shortened by 0.2 each.
TEST(Accumulation, EdgeBandDrawsTheValueHalfWayBetweenTheSides) {
    MemoryProvider p = splitRow(Vec3(1, 0, 0), 0.2f);
    Lighting l;
    float k = l.ambient + l.diffuse, sp = l.specular;
    Material red{Vec3(k + sp, sp, sp), sigmaFromOpacity(0.05f, 1.f)};
    Material blue{Vec3(sp, sp, k + sp), sigmaFromOpacity(0.1f, 1.f)};
    Material purple{Vec3(0.5f * k + sp, sp, 0.5f * k + sp), sigmaFromOpacity(0.075f, 1.f)};
    const float d = decodePlaneOffset(encodePlane(Vec3(1, 0, 0), 0.2f));
    for (bool forward : {true, false}) {
        View v = forward ? test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2)
                         : test::orthographicView(Vec3(20, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
        v.transferFunction = twoMaterials();
        v.tolerance = 0.f;
        RenderResult r = renderFloat(p, v, 0.4f);
        std::vector<std::pair<Material, float>> segs;
        for (int i = 0; i < 8; ++i) {
            if (forward) {
                segs.push_back({red, 0.5f + d - 0.2f});
                segs.push_back({purple, 0.4f});
                segs.push_back({blue, 0.5f - d - 0.2f});
            } else {
                segs.push_back({blue, 0.5f - d - 0.2f});
                segs.push_back({purple, 0.4f});
                segs.push_back({red, 0.5f + d - 0.2f});
            }
        }
        for (int px = 0; px < 4; ++px) expectPixel(r, px, compose(segs), 2e-4f);
        // And without the band, the step of PlanarInterfaceGivesTheExactColourSplit: not this.
        RenderResult step = renderFloat(p, v);
        EXPECT_GT(std::fabs(step.image.rgbaF[0] - r.image.rgbaF[0]) + std::fabs(step.image.rgbaF[2] - r.image.rgbaF[2]), 1e-3f);
    }
}

// Both sides transparent (B = 50, F = 200) and a spike of opacity at 125 between them: the edge
// band draws the transfer function averaged over the values it passes (the spike's entries
// summed over the 150 values from B to F), where a sharp step draws nothing; a spike outside
// [B, F] draws nothing either way.
TEST(Accumulation, EdgeBandBetweenTwoClearSidesDrawsTheVisibleValuesBetween) {
    MemoryProvider p = splitRow(Vec3(1, 0, 0), 0.2f);
    auto spikeAt = [](float at) {
        TransferFunctionSpec s;
        s.colors = {ColorPoint{0, 0, 1, 0}, ColorPoint{255, 0, 1, 0}};
        s.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{at - 5, 0.f}, OpacityPoint{at, 0.5f},
                       OpacityPoint{at + 5, 0.f}, OpacityPoint{255, 0.f}};
        return s;
    };
    View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
    v.tolerance = 0.f;
    v.lighting.specular = 0.f;
    v.transferFunction = spikeAt(125);
    RenderResult band = renderFloat(p, v, 0.4f);
    double sum = 0; // the spike's table entries, one per value of the 8-bit table
    for (int value = 121; value <= 129; ++value)
        sum += sigmaFromOpacity(0.5f * (1.f - std::fabs(float(value) - 125.f) / 5.f), 1.f);
    const double depth = 8 * 0.4 * sum / 150.0; // 8 voxels, a band 0.4 voxel long in each
    const float alpha = float(1.0 - std::exp(-depth));
    const float k = v.lighting.ambient + v.lighting.diffuse; // the plane faces the ray
    for (int px = 0; px < 4; ++px) expectPixel(band, px, Rgba{0.f, k * alpha, 0.f, alpha}, 2e-4f);
    EXPECT_GT(alpha, 0.05f);

    RenderResult step = renderFloat(p, v);
    EXPECT_EQ(step.image.rgbaF[3], 0.f) << "a sharp step between two clear sides";
    v.transferFunction = spikeAt(240);
    RenderResult outside = renderFloat(p, v, 0.4f);
    EXPECT_EQ(outside.image.rgbaF[3], 0.f) << "the spike is not between B and F";
}

// A label volume keeps the sharp step whatever splitEdgeWidth says: half way between labels 1
// and 3 lies label 2, which is not there.
TEST(Accumulation, LabelVolumesGetNoEdgeBand) {
    MemoryVolume mv;
    mv.info = test::scalarInfo(8, 4, 4);
    mv.info.kind = VolumeKind::Label;
    mv.brickEdge = 4;
    mv.value = [](int, int, int) { return std::uint16_t(1); };
    mv.splitOverride = [](int level, int, int, int, SplitVoxel& out) {
        if (level != 0) return false;
        out = makeSplitVoxel(3, 1, Vec3(1, 0, 0), 0.2f);
        return true;
    };
    MemoryProvider p(mv);
    View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
    v.transferFunction = TransferFunctionSpec{};
    v.transferFunction.labels = {LabelColor{1, 1, 0, 0, 0.1f}, LabelColor{2, 0, 1, 0, 1.f},
                                 LabelColor{3, 0, 0, 1, 0.1f}};
    v.lighting.specular = 0.f; // white highlights would read as green
    v.tolerance = 0.f;
    RenderResult r = renderFloat(p, v, 2.f);
    for (int px = 0; px < 4; ++px) EXPECT_LT(r.image.rgbaF[std::size_t(4 * px + 1)], 1e-6f) << px;
    EXPECT_GT(r.image.rgbaF[0], 0.05f); // red and blue are drawn
    EXPECT_GT(r.image.rgbaF[2], 0.05f);
}

TEST(Accumulation, UniformVoxelIsShadedWithItsGradientNormalAndAmbientWithout) {
    // Uniform voxels of 200 (blue, 0.1 per voxel); the store's gradient normal in the plane word
    // (store/uniform_normals.h), here tilted 60 degrees from the ray: n.l = 0.5.
    const Vec3 tilted = normalize(Vec3(1.f, std::sqrt(3.f), 0.f));
    for (bool withNormal : {true, false}) {
        MemoryVolume mv;
        mv.info = test::scalarInfo(8, 4, 4);
        mv.brickEdge = 4;
        mv.value = [](int, int, int) { return std::uint16_t(200); };
        mv.splitOverride = [&](int level, int i, int j, int k, SplitVoxel& out) {
            if (level != 0) return false;
            // A corner voxel of each brick, off the rays' rows, differs: the bricks keep their
            // payloads (a brick of one value is drawn as a whole, unlit).
            out = makeUniformVoxel(i % 4 == 0 && j == 0 && k == 0 ? 50 : 200);
            if (withNormal) out.plane = encodeUniformNormal(tilted);
            return true;
        };
        MemoryProvider p(mv);
        for (BlendMode blend : {BlendMode::Composite, BlendMode::Maximum}) {
            View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
            v.transferFunction = twoMaterials();
            v.tolerance = 0.f;
            v.blend = blend;
            RenderResult r = renderFloat(p, v);
            Lighting l;
            const float sigF = sigmaFromOpacity(0.1f, 1.f);
            if (blend == BlendMode::Maximum) { // unlit either way
                const float a = 1.f - std::exp(-sigF);
                for (int px = 0; px < 4; ++px) expectPixel(r, px, Rgba{0.f, 0.f, a, a}, 2e-5f);
                continue;
            }
            const float nl = dot(decodeUniformNormal(encodeUniformNormal(tilted)), Vec3(1, 0, 0));
            EXPECT_NEAR(nl, 0.5f, 1e-4f);
            const float k = withNormal ? l.ambient + l.diffuse * nl : l.ambient;
            const float spec = withNormal ? l.specular * std::pow(nl, l.shininess) : 0.f;
            Material blue{Vec3(spec, spec, k + spec), sigF};
            std::vector<std::pair<Material, float>> segs(8, {blue, 1.f});
            for (int px = 0; px < 4; ++px) expectPixel(r, px, compose(segs), 2e-5f);
        }
    }
}

TEST(Accumulation, PreintegrationCountsABandThinnerThanAStep) {
    // A ramp along x, 4 per voxel (voxel i holds 4 i), and a transfer function opaque only on
    // value 101 (its table entry spans [100.5, 101.5): a quarter of a voxel, thinner than the
    // half-voxel step, whose samples are 2 apart in value). The band's alpha along x is
    // 1 - exp(-sigma * 0.25 mm). Read at the samples, a pixel sees it in full or not at all,
    // depending on where its (jittered) samples fall; pre-integrated, nearly every pixel does.
    MemoryVolume mv;
    mv.info = test::scalarInfo(64, 4, 4);
    mv.brickEdge = 16;
    mv.value = [](int i, int, int) { return std::uint16_t(4 * i); };
    MemoryProvider p(mv);
    const float sigma = sigmaFromOpacity(0.9f, 1.f);
    const float want = 1.f - std::exp(-sigma * 0.25f);
    float spread[2] = {0.f, 0.f}, mean[2] = {0.f, 0.f};
    for (bool preintegration : {false, true}) {
        View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 2.f, 8, 8);
        v.transferFunction.colors = {ColorPoint{0, 1, 1, 1}, ColorPoint{255, 1, 1, 1}};
        v.transferFunction.opacities = {OpacityPoint{100, 0.f}, OpacityPoint{101, 0.9f},
                                        OpacityPoint{102, 0.f}};
        v.method = Method::Linear;
        v.tolerance = 0.f;
        v.preintegration = preintegration;
        RenderResult r = renderFloat(p, v);
        float lo = 1.f, hi = 0.f;
        for (int px = 0; px < 64; ++px) {
            const float a = r.image.rgbaF[std::size_t(4 * px + 3)];
            lo = std::min(lo, a);
            hi = std::max(hi, a);
            mean[preintegration] += a / 64.f;
        }
        spread[preintegration] = hi - lo;
    }
    // Pre-integrated, most pixels get the band's alpha to float precision; those whose step
    // around the band's sample reaches past that sample's cell lose the part beyond it (the
    // values are held within the cell's corners), so the spread is smaller, not nil.
    EXPECT_GT(spread[0], 0.5f) << "read at the samples, some pixels see the band and some miss it";
    EXPECT_LT(spread[1], 0.5f * spread[0]) << "pre-integrated, the pixels see it more alike";
    EXPECT_NEAR(mean[1], want, 0.1f * want);
    EXPECT_LT(std::fabs(mean[1] - want), std::fabs(mean[0] - want));
}

TEST(Accumulation, RayParallelToThePlaneSeesOneMaterial) {
    // Plane y = centre: rows at y = j + 0.75 are on F, rows at j + 0.25 on B.
    MemoryProvider p = splitRow(Vec3(0, 1, 0), 0.f);
    View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 2.f, 1, 8);
    v.camera.viewUp = Vec3(0, 1, 0); // image rows run along y
    v.transferFunction = twoMaterials();
    v.tolerance = 0.f;
    RenderResult r = renderFloat(p, v);
    Lighting l; // the normal is perpendicular to the ray: ambient only, no specular
    Material red{Vec3(l.ambient, 0, 0), sigmaFromOpacity(0.05f, 1.f)};
    Material blue{Vec3(0, 0, l.ambient), sigmaFromOpacity(0.1f, 1.f)};
    for (int row = 0; row < 8; ++row) {
        float y = 4.f - (float(row) + 0.5f) * 0.5f; // top row first
        bool front = y - std::floor(y) > 0.5f;
        expectPixel(r, row, compose({{front ? blue : red, 8.f}}));
    }
}

// Parallel to the plane inside the edge band (width 0.8 voxel, so the rows at 0.25 voxel from
// the plane are in it), a ray keeps the band's value at its distance: 50 + 150 (0.5 ± 0.3125),
// read from the table's entries 172 (F side) and 78 (B side).
TEST(Accumulation, RayParallelToThePlaneInsideTheBandSeesTheBandsValueThere) {
    MemoryProvider p = splitRow(Vec3(0, 1, 0), 0.f);
    View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 2.f, 1, 8);
    v.camera.viewUp = Vec3(0, 1, 0);
    v.transferFunction = twoMaterials();
    v.tolerance = 0.f;
    RenderResult r = renderFloat(p, v, 0.8f);
    Lighting l; // the normal is perpendicular to the ray: ambient only
    auto at = [&](int entry) {
        const float t = float(entry - 50) / 150.f; // red at 50 to blue at 200, 0.05 to 0.1
        return Material{Vec3(l.ambient * (1.f - t), 0, l.ambient * t), sigmaFromOpacity(0.05f + 0.05f * t, 1.f)};
    };
    for (int row = 0; row < 8; ++row) {
        float y = 4.f - (float(row) + 0.5f) * 0.5f;
        bool front = y - std::floor(y) > 0.5f;
        expectPixel(r, row, compose({{at(front ? 172 : 78), 8.f}}), 2e-4f);
    }
}

TEST(Accumulation, PlaneOutsideTheSegmentGivesOneMaterial) {
    // The plane cuts only the (+x, +y) corner of each voxel; rays at local y = -0.25 miss it.
    MemoryProvider p = splitRow(normalize(Vec3(1, 1, 0)), 0.6f);
    Lighting l;
    float k = l.ambient + l.diffuse * float(M_SQRT1_2);
    float spec = l.specular * std::pow(float(M_SQRT1_2), l.shininess);
    Material red{Vec3(k + spec, spec, spec), sigmaFromOpacity(0.05f, 1.f)};
    for (bool forward : {true, false}) {
        Vec3 eye = forward ? Vec3(-5, 1.25f, 2) : Vec3(20, 1.25f, 2);
        View v = test::orthographicView(eye, Vec3(4, 1.25f, 2), Vec3(0, 0, 1), 0.5f, 1, 1);
        v.transferFunction = twoMaterials();
        v.tolerance = 0.f;
        RenderResult r = renderFloat(p, v);
        expectPixel(r, 0, compose({{red, 8.f}}), 1e-4f);
    }
}

// Maximum intensity projection: the largest value the transfer function shows, in its colour
// and opacity, for every method; a brighter value made transparent does not count.
TEST(Accumulation, MaximumIsTheLargestVisibleValue) {
    MemoryVolume mv;
    mv.info = test::scalarInfo(16, 4, 4);
    mv.brickEdge = 4;
    mv.value = [](int i, int, int) {
        return std::uint16_t(i >= 5 && i <= 8 ? 200 : (i == 12 ? 250 : 100));
    };
    MemoryProvider p(mv);
    TransferFunctionSpec tf;
    tf.colors = {ColorPoint{0, 0, 1, 0}, ColorPoint{100, 1, 0, 0}, ColorPoint{200, 0, 0, 1},
                 ColorPoint{255, 0, 1, 0}};
    // Nothing above 200 is visible, so neither the 250 voxel nor linear's samples between it
    // and its neighbours count.
    tf.opacities = {OpacityPoint{0, 0}, OpacityPoint{99, 0}, OpacityPoint{100, 0.1f},
                    OpacityPoint{200, 0.5f}, OpacityPoint{200.5, 0}, OpacityPoint{255, 0}};
    for (Method m : {Method::Split, Method::Nearest, Method::Linear})
        for (bool forward : {true, false}) {
            View v = forward ? test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2)
                             : test::orthographicView(Vec3(25, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 2, 2);
            v.transferFunction = tf;
            v.method = m;
            v.tolerance = 0.f;
            v.blend = BlendMode::Maximum;
            RenderResult r = renderFloat(p, v);
            for (int px = 0; px < 4; ++px) expectPixel(r, px, Rgba{0.f, 0.f, 0.5f, 0.5f}, 2e-6f);
        }
}

TEST(Accumulation, MaximumOfASplitVoxelIsTheSidesTheRayCrosses) {
    // The plane cuts only the (+x, +y) corner of each voxel (F = 200 there, B = 50 elsewhere).
    MemoryProvider p = splitRow(normalize(Vec3(1, 1, 0)), 0.6f);
    for (float y : {1.25f, 1.95f}) { // misses the corner: B only; crosses it: F and B
        View v = test::orthographicView(Vec3(-5, y, 2), Vec3(4, y, 2), Vec3(0, 0, 1), 0.1f, 1, 1);
        v.transferFunction = twoMaterials();
        v.tolerance = 0.f;
        v.blend = BlendMode::Maximum;
        RenderResult r = renderFloat(p, v);
        const bool front = y > 1.5f;
        const float a = front ? 0.1f : 0.05f;
        expectPixel(r, 0, front ? Rgba{0.f, 0.f, a, a} : Rgba{a, 0.f, 0.f, a}, 2e-6f);
    }
}

TEST(Accumulation, EarlyTerminationStopsAtAlpha099) {
    MemoryVolume mv;
    mv.info = test::scalarInfo(16, 4, 4);
    mv.brickEdge = 4;
    mv.value = [](int i, int, int) { return std::uint16_t(100 + i % 3); };
    MemoryProvider p(mv);
    View v = test::orthographicView(Vec3(-5, 2, 2), Vec3(0, 2, 2), Vec3(0, 0, 1), 0.5f, 1, 1);
    v.transferFunction = test::constantOpacity(0.9f);
    v.tolerance = 0.f;
    RenderResult r = renderFloat(p, v);
    float a = r.image.rgbaF[3];
    EXPECT_GE(a, 0.99f);
    EXPECT_LT(a, 0.9991f); // it stopped after the voxel that crossed 0.99 (0.999 after 3)
}

} // namespace
} // namespace svr
