// No cracks, no double counting: a volume whose every value has the same opacity gives, at
// every tau and from random views, the same alpha per pixel as level 0 (within 1e-3), for all
// three methods, including rays along brick faces, through brick corners, and from cameras
// inside the volume and inside a brick. Also drawing from ancestors when bricks are missing.
#include <gtest/gtest.h>

#include <random>

#include "render/cpu_renderer.h"
#include "render_test_util.h"

namespace svr {
namespace {

using test::MemoryProvider;
using test::MemoryVolume;

MemoryVolume noisyVolume(Vec3 spacing) {
    MemoryVolume v;
    v.info = test::scalarInfo(40, 36, 28, spacing);
    v.brickEdge = 8;
    v.value = [](int i, int j, int k) {
        if (i < 16 && j < 16) return std::uint16_t(120); // some uniform bricks too
        std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^
                          std::uint32_t(k) * 83492791u;
        return std::uint16_t(1 + (h >> 7) % 250);
    };
    return v;
}

std::vector<float> alphas(CpuRenderer& r, MemoryProvider& p, View v, float tau) {
    v.tolerance = tau;
    RenderOptions o;
    o.floatImage = true;
    RenderResult res = r.render(p, v, o);
    std::vector<float> a;
    for (std::size_t i = 3; i < res.image.rgbaF.size(); i += 4) a.push_back(res.image.rgbaF[i]);
    return a;
}

void expectSameAlphaAtEveryTau(CpuRenderer& r, MemoryProvider& p, const View& base,
                               const std::string& name) {
    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
        View v = base;
        v.method = m;
        std::vector<float> ref = alphas(r, p, v, 0.f);
        float maxRef = *std::max_element(ref.begin(), ref.end());
        EXPECT_GT(maxRef, 0.05f) << name; // the view does see the volume
        for (float tau : {0.7f, 1.f, 2.f, 4.f, 8.f, 16.f, 1e6f}) {
            std::vector<float> a = alphas(r, p, v, tau);
            float worst = 0.f;
            for (std::size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - ref[i]));
            EXPECT_LE(worst, 1e-3f) << name << " " << toString(m) << " tau " << tau;
        }
    }
}

View perspective(Vec3 eye, Vec3 focal) {
    View v;
    v.camera.position = eye;
    v.camera.focalPoint = focal;
    v.camera.viewUp = Vec3(0.3f, 0.2f, 1.f);
    v.camera.viewAngle = 50.f;
    v.width = 40;
    v.height = 32;
    v.transferFunction = test::constantOpacity(0.02f);
    return v;
}

TEST(NoCracks, RandomViewsAtEveryTolerance) {
    for (Vec3 spacing : {Vec3(1.f), Vec3(1.f, 1.3f, 0.7f)}) {
        MemoryProvider p(noisyVolume(spacing));
        CpuRenderer r(2);
        Vec3 extent = Vec3(40, 36, 28) * spacing;
        std::mt19937 rng(7);
        std::uniform_real_distribution<float> u(-1.f, 1.f);
        for (int view = 0; view < 4; ++view) {
            Vec3 dir = normalize(Vec3(u(rng), u(rng), u(rng)));
            Vec3 focal = extent * 0.5f + Vec3(u(rng), u(rng), u(rng)) * 4.f;
            View v = perspective(focal + dir * 90.f, focal);
            if (view % 2) {
                v.camera.parallelProjection = true;
                v.camera.parallelScale = 30.f;
            }
            expectSameAlphaAtEveryTau(r, p, v, "random view " + std::to_string(view));
        }
    }
}

TEST(NoCracks, CameraInsideTheVolumeAndInsideABrick) {
    MemoryProvider p(noisyVolume(Vec3(1.f)));
    CpuRenderer r(2);
    // Inside brick (2, 2, 1), looking along a diagonal; then at a brick corner exactly.
    expectSameAlphaAtEveryTau(r, p, perspective(Vec3(20.5f, 19.3f, 11.1f), Vec3(40, 0, 28)), "inside brick");
    expectSameAlphaAtEveryTau(r, p, perspective(Vec3(16.f, 16.f, 16.f), Vec3(0, 3, 1)), "at a corner");
}

TEST(NoCracks, RaysAlongBrickFacesAndThroughBrickCorners) {
    MemoryProvider p(noisyVolume(Vec3(1.f)));
    CpuRenderer r(2);
    // Orthographic along -z with pixel centres on integer x and y: every brick face x = 8k,
    // y = 8k carries a row of rays, the volume's faces x = 0, y = 0 too.
    View faces = test::orthographicView(Vec3(19.5f, 17.5f, 50.f), Vec3(19.5f, 17.5f, 0.f), Vec3(0, 1, 0),
                                 18.f, 40, 36);
    faces.transferFunction = test::constantOpacity(0.02f);
    expectSameAlphaAtEveryTau(r, p, faces, "brick faces");
    // The centre pixel of an odd image passes exactly through the brick corner (16, 16, 16).
    View corner = test::orthographicView(Vec3(16.f) - normalize(Vec3(1.f)) * 60.f, Vec3(16.f),
                                  Vec3(0, 0, 1), 10.f, 21, 21);
    corner.transferFunction = test::constantOpacity(0.02f);
    expectSameAlphaAtEveryTau(r, p, corner, "brick corner");
}

TEST(NoCracks, FacesRaysMatchTheAnalyticLength) {
    // Along -z the chord is the whole depth: alpha must be the analytic value on brick faces.
    MemoryProvider p(noisyVolume(Vec3(1.f)));
    CpuRenderer r(2);
    View v = test::orthographicView(Vec3(19.5f, 17.5f, 50.f), Vec3(19.5f, 17.5f, 0.f), Vec3(0, 1, 0), 18.f, 40, 36);
    v.transferFunction = test::constantOpacity(0.02f);
    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
        v.method = m;
        std::vector<float> a = alphas(r, p, v, 4.f);
        float expect = test::expectedAlpha(0.02f, 1.f, 28.f);
        // Column c sits at world x = c, row r at y = 35 - r: column 0 is the face x = 0.
        for (int row = 0; row < 36; ++row)
            for (int col = 0; col < 40; ++col)
                ASSERT_NEAR(a[std::size_t(row * 40 + col)], expect, 1e-5f) << row << " " << col;
    }
}

TEST(NoCracks, AncestorsStandInForMissingBricks) {
    MemoryProvider p(noisyVolume(Vec3(1.f)));
    View v = perspective(Vec3(-30.f, -20.f, 40.f), Vec3(20, 18, 14));
    v.tolerance = 0.f;
    int top = p.geometry().levelCount - 1;
    auto full = test::prepare(p, v);
    auto partial = test::prepare(p, v, [top](const BrickKey& k) { return k.level == top || k.x % 2; });
    EXPECT_GT(partial->cut.missing, 0);
    EXPECT_EQ(full->cut.missing, 0);
    RayCaster a{full->frame}, b{partial->frame};
    for (int px = 0; px < v.width * v.height; ++px) {
        Vec3 o, d;
        full->frame.camera.ray(px % v.width, px / v.width, o, d);
        ASSERT_NEAR(a.trace(o, d).a, b.trace(o, d).a, 1e-3f);
    }
}

} // namespace
} // namespace svr
