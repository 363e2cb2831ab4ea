// The render API on the CPU backend: backend choice, transfer-function changes without the
// database, empty-space skipping (bricks, macro cells, pixels) changing nothing, labels, anisotropic spacing, stats.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/presets.h"
#include "render/ray_caster.h"
#include "render_test_util.h"

namespace svr {
namespace {

using test::MemoryProvider;
using test::MemoryVolume;

MemoryVolume sphere(int n) {
    MemoryVolume v;
    v.info = test::scalarInfo(n, n, n);
    v.brickEdge = 8;
    v.value = [n](int i, int j, int k) {
        float c = float(n) * 0.5f;
        float r = length(Vec3(float(i) + 0.5f - c, float(j) + 0.5f - c, float(k) + 0.5f - c));
        return std::uint16_t(r < float(n) * 0.35f ? 200 : (r < float(n) * 0.45f ? 90 : 10));
    };
    return v;
}

View sphereView(int n) {
    View v;
    v.camera.position = Vec3(float(n) * 0.5f, -float(n) * 2.f, float(n) * 0.7f);
    v.camera.focalPoint = Vec3(float(n) * 0.5f);
    v.camera.viewUp = Vec3(0, 0, 1);
    v.width = 48;
    v.height = 40;
    v.tolerance = 2.f;
    v.transferFunction.colors = {ColorPoint{0, 1, 0, 0}, ColorPoint{255, 0, 1, 0}};
    v.transferFunction.opacities = {OpacityPoint{0, 0}, OpacityPoint{50, 0}, OpacityPoint{80, 0.3f},
                                    OpacityPoint{255, 0.8f}};
    return v;
}

TEST(Renderer, BackendChoice) {
    EXPECT_STREQ(makeRenderer("cpu", 1)->name(), "cpu");
    EXPECT_THROW(makeRenderer("gpu"), Error);
#if defined(SVR_TEST_NO_CUDA)
    EXPECT_THROW(makeRenderer("cuda"), Error);
#endif
}

TEST(Renderer, TransferFunctionChangeDoesNotTouchTheDatabase) {
    MemoryProvider p(sphere(32));
    CpuRenderer r(2);
    View v = sphereView(32);
    RenderResult first = r.render(p, v);
    std::int64_t calls = p.brickCalls();
    EXPECT_GT(calls, 0);
    EXPECT_EQ(first.stats.bricksLoaded, calls);
    View recoloured = v;
    recoloured.transferFunction.colors = {ColorPoint{0, 0, 0, 1}, ColorPoint{255, 1, 1, 0}};
    RenderResult second = r.render(p, recoloured);
    EXPECT_EQ(p.brickCalls(), calls); // same cut, same bricks: nothing asked of the provider
    EXPECT_EQ(second.stats.bricksLoaded, 0);
    EXPECT_NE(first.image.rgba, second.image.rgba);
    RenderResult third = r.render(p, v);
    EXPECT_EQ(first.image.rgba, third.image.rgba);
    EXPECT_EQ(p.brickCalls(), calls);
}

// Skipping changes nothing, to the bit: a voxel walk that resumes after skipped cells meets
// every face at the t the unskipped walk does (VoxelDda::nextFace). Within a tolerance it would
// not do: where a ray runs nearly along a split voxel's plane, a drift of 1e-4 in t moves the
// edge band's value across a transfer-function entry and the pixel by several 1/255.

TEST(Renderer, EmptySpaceSkippingChangesNothing) {
    MemoryProvider p(sphere(48)); // its corner bricks hold only the transparent value
    CpuRenderer r(2);
    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
        View v = sphereView(48);
        v.method = m;
        v.tolerance = 0.f; // level 0, where whole bricks are empty
        RenderOptions skip, noSkip;
        skip.floatImage = noSkip.floatImage = true;
        noSkip.skipEmpty = false;
        RenderResult a = r.render(p, v, skip), b = r.render(p, v, noSkip);
        EXPECT_LT(a.stats.cutNodes, b.stats.cutNodes);
        for (std::size_t i = 0; i < a.image.rgbaF.size(); ++i)
            ASSERT_EQ(a.image.rgbaF[i], b.image.rgbaF[i]) << toString(m) << " value " << i;
    }
}

// Sparse features in bricks that are mostly transparent: a shell thick enough to survive the
// coarse levels, single bright voxels on macro-cell borders (indices 0 and 3 modulo 4, first and
// last voxels of cells),
// split voxels with planes on level 1.
MemoryVolume sparse(int n) {
    MemoryVolume v;
    v.info = test::scalarInfo(n, n, n, Vec3(0.8f, 1.f, 1.3f));
    v.brickEdge = 16;
    v.value = [n](int i, int j, int k) {
        float c = float(n) * 0.5f;
        float r = length(Vec3(float(i) + 0.5f - c, float(j) + 0.5f - c, float(k) + 0.5f - c));
        if (std::fabs(r - float(n) * 0.3f) < 3.f) return std::uint16_t(150);
        std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^
                          std::uint32_t(k) * 83492791u;
        bool border = i % 4 == 0 || i % 4 == 3 || j % 4 == 0 || k % 4 == 3;
        return std::uint16_t(border && h % 97 == 0 ? 240 : 10);
    };
    v.splitOverride = [n](int level, int i, int j, int k, SplitVoxel& out) {
        if (level != 1 || (i + j + k) % 5 != 0) return false;
        Vec3 p = Vec3(float(i) + 0.5f, float(j) + 0.5f, float(k) + 0.5f) - Vec3(float(n) * 0.25f);
        out = makeSplitVoxel(200, 10, normalize(p + Vec3(0.1f, 0.2f, 0.3f)), 0.2f);
        return true;
    };
    return v;
}

TEST(Renderer, EmptyCellsAndPixelsChangeNothing) {
    const int n = 64;
    MemoryProvider p(sparse(n));
    CpuRenderer r(2);
    const Vec3 centre(float(n) * 0.4f, float(n) * 0.5f, float(n) * 0.65f);
    struct Case {
        Vec3 position;
        bool parallel, inside;
    };
    // Outside on two sides, far off to one side (the volume in a corner of the image), inside.
    const Case cases[] = {{Vec3(-60.f, -90.f, 40.f), false, false},
                          {Vec3(120.f, 20.f, -70.f), true, false},
                          {Vec3(-150.f, 200.f, 300.f), false, false},
                          {centre, false, true}};
    for (Method m : {Method::Split, Method::Nearest, Method::Linear})
        for (float tau : {0.f, 3.f})
            for (const Case& c : cases)
                for (BlendMode blend : {BlendMode::Composite, BlendMode::Maximum}) {
                    View v = sphereView(n);
                    v.method = m;
                    v.blend = blend;
                    v.tolerance = tau;
                    v.camera.position = c.position;
                    v.camera.focalPoint = c.inside ? centre + Vec3(5.f, 1.f, 0.5f) : centre;
                    v.camera.parallelProjection = c.parallel;
                    v.camera.parallelScale = 40.f;
                    v.transferFunction.opacities = {OpacityPoint{0, 0}, OpacityPoint{120, 0},
                                                    OpacityPoint{150, 0.4f}, OpacityPoint{255, 0.9f}};
                    RenderOptions skip, noSkip;
                    skip.floatImage = noSkip.floatImage = true;
                    noSkip.skipEmpty = false;
                    RenderResult a = r.render(p, v, skip), b = r.render(p, v, noSkip);
                    float alpha = 0.f;
                    for (std::size_t i = 0; i < a.image.rgbaF.size(); ++i) {
                        ASSERT_EQ(a.image.rgbaF[i], b.image.rgbaF[i])
                            << toString(m) << " tau " << tau << " pixel " << i / 4;
                        alpha += a.image.rgbaF[i] * (i % 4 == 3 ? 1.f : 0.f);
                    }
                    EXPECT_GT(alpha, 1.f) << toString(m) << " case " << (&c - cases)
                                          << ": the view must see something";
                }
}

// One context through transfer functions that change what is visible (the occupancy it keeps per
// brick must follow), at an image size whose depth tiles are partial at the right and bottom.
TEST(Renderer, SkippingFollowsOpacityChangesInOneContext) {
    const int n = 64;
    MemoryProvider p(sparse(n));
    CpuRenderer r(2);
    auto skipping = r.makeContext();
    View v = sphereView(n);
    v.width = 47;
    v.height = 33;
    v.tolerance = 0.f; // level 0, where the single bright voxels are
    const std::vector<std::vector<OpacityPoint>> opacities = {
        {OpacityPoint{0, 0}, OpacityPoint{120, 0}, OpacityPoint{150, 0.4f}, OpacityPoint{255, 0.9f}},
        {OpacityPoint{0, 0}, OpacityPoint{160, 0}, OpacityPoint{190, 0.9f}, OpacityPoint{255, 0.9f}},
        {OpacityPoint{0, 0.05f}, OpacityPoint{255, 0.9f}}, // everything visible
        {OpacityPoint{0, 0}, OpacityPoint{120, 0}, OpacityPoint{150, 0.4f}, OpacityPoint{255, 0.9f}}};
    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
        v.method = m;
        for (std::size_t t = 0; t < opacities.size(); ++t) {
            v.transferFunction.opacities = opacities[t];
            RenderOptions skip, noSkip;
            skip.floatImage = noSkip.floatImage = true;
            noSkip.skipEmpty = false;
            RenderResult a = r.renderImage(*skipping, p, v, skip), b = r.render(p, v, noSkip);
            ASSERT_EQ(a.image.rgbaF.size(), b.image.rgbaF.size());
            float alpha = 0.f;
            for (std::size_t i = 0; i < a.image.rgbaF.size(); ++i) {
                ASSERT_EQ(a.image.rgbaF[i], b.image.rgbaF[i])
                    << toString(m) << " transfer function " << t << " pixel " << i / 4;
                alpha += i % 4 == 3 ? a.image.rgbaF[i] : 0.f;
            }
            EXPECT_GT(alpha, 1.f) << toString(m) << " transfer function " << t;
        }
    }
}

TEST(Renderer, StatsDescribeTheFrame) {
    MemoryProvider p(sphere(32));
    CpuRenderer r(2);
    View v = sphereView(32);
    RenderResult res = r.render(p, v);
    const RenderStats& s = res.stats;
    EXPECT_TRUE(s.final);
    EXPECT_EQ(s.bricksMissing, 0);
    std::int64_t sum = 0;
    for (auto n : s.levelHistogram) sum += n;
    EXPECT_EQ(sum, s.leaves);
    EXPECT_GT(s.cutBytes, 0u);
    EXPECT_EQ(s.bytesResident, s.cutBytes);
    EXPECT_FLOAT_EQ(s.tolerance, 2.f);
    v.tolerance = 16.f;
    RenderResult coarse = r.render(p, v);
    EXPECT_LT(coarse.stats.cutBytes, s.cutBytes);
    EXPECT_NE(statsToJson(s).find("\"final\":true"), std::string::npos);
}

TEST(Renderer, NearestAndSplitNeverMixLabelsLinearDoes) {
    MemoryVolume mv;
    mv.info = test::scalarInfo(32, 32, 32);
    mv.info.kind = VolumeKind::Label;
    mv.brickEdge = 8;
    mv.value = [](int i, int j, int k) {
        float r = length(Vec3(float(i) - 15.5f, float(j) - 15.5f, float(k) - 15.5f));
        return std::uint16_t(r < 9.f ? 3 : (r < 13.f ? 1 : 0));
    };
    MemoryProvider p(mv);
    CpuRenderer r(2);
    View v = sphereView(32);
    v.tolerance = 6.f;
    v.lighting.specular = 0.f; // specular highlights are white: they would read as green
    v.transferFunction = TransferFunctionSpec{};
    v.transferFunction.labels = {LabelColor{1, 1, 0, 0, 0.3f}, LabelColor{2, 0, 1, 0, 1.f},
                                 LabelColor{3, 0, 0, 1, 0.3f}};
    // Cut the outer shell open so rays see the inner label through the interface.
    v.clip = true;
    v.clipBox = Box{Vec3(0.f), Vec3(32.f, 15.f, 32.f)};
    auto greenPixels = [&](Method m) {
        v.method = m;
        RenderOptions o;
        o.floatImage = true;
        RenderResult res = r.render(p, v, o);
        int green = 0;
        for (std::size_t i = 0; i < res.image.rgbaF.size(); i += 4)
            green += res.image.rgbaF[i + 1] > 0.01f;
        return green;
    };
    EXPECT_EQ(greenPixels(Method::Nearest), 0);
    EXPECT_EQ(greenPixels(Method::Split), 0);
    EXPECT_GT(greenPixels(Method::Linear), 0); // interpolating labels 1 and 3 gives 2: bleeding
}

TEST(Renderer, AnisotropicSpacingKeepsTheShape) {
    // 16 x 16 x 8 voxels of 1 x 1 x 2 mm: a 16 mm cube. Its silhouette is a square from the
    // front and from above alike.
    MemoryVolume mv;
    mv.info = test::scalarInfo(16, 16, 8, Vec3(1.f, 1.f, 2.f));
    mv.brickEdge = 8;
    mv.value = [](int, int, int) { return std::uint16_t(100); };
    MemoryProvider p(mv);
    CpuRenderer r(2);
    auto extent = [&](Vec3 eye, Vec3 up) {
        View v = test::orthographicView(eye, Vec3(8.f), up, 16.f, 32, 32);
        v.transferFunction = test::constantOpacity(0.5f);
        RenderOptions o;
        o.floatImage = true;
        RenderResult res = r.render(p, v, o);
        int cols = 0, rows = 0;
        for (int y = 0; y < 32; ++y) rows += res.image.rgbaF[std::size_t(4 * (y * 32 + 16) + 3)] > 0.5f;
        for (int x = 0; x < 32; ++x) cols += res.image.rgbaF[std::size_t(4 * (16 * 32 + x) + 3)] > 0.5f;
        return std::make_pair(cols, rows);
    };
    auto front = extent(Vec3(8, -40, 8), Vec3(0, 0, 1));
    auto top = extent(Vec3(8, 8, 60), Vec3(0, 1, 0));
    EXPECT_EQ(front.first, 16);
    EXPECT_EQ(front.second, 16);
    EXPECT_EQ(top.first, 16);
    EXPECT_EQ(top.second, 16);
}

TEST(Renderer, EmptyAndFullyOpaqueVolumesHaveNoNaN) {
    MemoryProvider p(sphere(16));
    CpuRenderer r(2);
    View v = sphereView(16);
    for (float a : {0.f, 1.f}) {
        v.transferFunction = test::constantOpacity(a);
        v.background = Rgba{0.2f, 0.3f, 0.4f, 1.f};
        RenderOptions o;
        o.floatImage = true;
        RenderResult res = r.render(p, v, o);
        for (float x : res.image.rgbaF) ASSERT_TRUE(std::isfinite(x));
        if (a == 0.f) {
            EXPECT_EQ(res.stats.cutNodes, 0);
            EXPECT_EQ(res.image.rgba[0], 51);
            EXPECT_EQ(res.image.rgba[3], 255);
        }
    }
}

TEST(Renderer, PixelJitterIsAFractionThatNeighboursDoNotShare) {
    std::set<float> seen;
    for (int y = 0; y < 64; ++y)
        for (int x = 0; x < 64; ++x) {
            const float j = RayCaster::pixelJitter(x, y);
            ASSERT_GE(j, 0.f);
            ASSERT_LT(j, 1.f);
            seen.insert(j);
            if (x > 0) {
                EXPECT_NE(j, RayCaster::pixelJitter(x - 1, y));
            }
        }
    EXPECT_GT(seen.size(), 4000u); // of 4096 pixels
    float mean = 0.f;
    for (float j : seen) mean += j / float(seen.size());
    EXPECT_NEAR(mean, 0.5f, 0.02f);
}

TEST(Renderer, LinearJitterChangesWhereSamplesFallNotWhatAUniformRegionAbsorbs) {
    MemoryProvider p(sphere(32));
    View v = defaultView(p.volume());
    v.width = 40;
    v.height = 30;
    v.method = Method::Linear;
    v.tolerance = 0.f;
    CpuRenderer r(2);
    RenderOptions on, off;
    on.floatImage = off.floatImage = true;
    off.linearJitter = false;
    RenderResult a = r.render(p, v, on), b = r.render(p, v, off);
    double differ = 0.0;
    for (std::size_t i = 0; i < a.image.rgbaF.size(); ++i)
        differ += std::fabs(a.image.rgbaF[i] - b.image.rgbaF[i]);
    EXPECT_GT(differ, 0.0) << "the jitter moved no sample";
    // Both integrate the same volume: the mean alpha agrees to a few percent.
    double alphaA = 0.0, alphaB = 0.0;
    for (std::size_t i = 3; i < a.image.rgbaF.size(); i += 4) {
        alphaA += a.image.rgbaF[i];
        alphaB += b.image.rgbaF[i];
    }
    EXPECT_NEAR(alphaA, alphaB, 0.03 * alphaB);
    RenderOptions bad;
    bad.linearStepScale = 0.f;
    EXPECT_THROW(r.render(p, v, bad), Error);
}

TEST(Renderer, DefaultViewFramesTheVolume) {
    MemoryProvider p(sphere(32));
    View v = defaultView(p.volume());
    EXPECT_EQ(v.transferFunction.preset, "auto");
    v.width = 40;
    v.height = 30;
    CpuRenderer r(2);
    RenderOptions o;
    o.floatImage = true;
    RenderResult res = r.render(p, v, o);
    // The border rows are empty, the centre is not.
    EXPECT_EQ(res.image.rgbaF[3], 0.f);
    EXPECT_GT(res.image.rgbaF[std::size_t(4 * (15 * 40 + 20) + 3)], 0.1f);
    VolumeInfo ct = p.volume();
    ct.mapping.unit = "HU";
    EXPECT_EQ(defaultView(ct).transferFunction.preset, "ct-bone");
    ct.kind = VolumeKind::Label;
    EXPECT_EQ(defaultView(ct).transferFunction.preset, "labels");
}

} // namespace
} // namespace svr
