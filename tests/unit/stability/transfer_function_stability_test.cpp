// Stability where the transfer function or the data is extreme (SPEC §9): impulsive (spike)
// transfer functions, empty and fully opaque volumes, degenerate gradients.
#include <algorithm>

#include "phantoms/phantom.h"
#include "stability_util.h"

namespace svr::stability {
namespace {

// Shells of values 40..240 and a ball of 255 on zero, a spike TF at 120 (one shell). At level 0:
// split is made of uniform level-0 voxels, so its alpha equals nearest's exactly; every method
// shows the 120 shell through the centre; and outside that shell's projected radius the rays
// cross only the 40 and 80 shells, whose edges (0 <-> 40, 0 <-> 80) cannot interpolate to 120,
// so every method leaves those pixels empty. (No ordering between linear and nearest is
// provable: trilinear samples at half-voxel steps can miss the +-2 wide spike at an edge, and
// do: at the centre linear collects 0.96 against nearest's 0.98 with opacity 0.8.)
// Rendered without empty-space skipping: see EmptySpaceSkippingKeepsThinFeatures for why.
TEST(Stability, ImpulsiveTransferFunction) {
    PhantomPtr shells = createPhantom("shells", {48, 48, 48});
    auto d = buildTemp(*shells, 8);
    View v = orthographicView(Vec3(24, 24, -60), Vec3(24, 24, 24), Vec3(0, 1, 0), 24.f, 48, 48);
    v.transferFunction.colors = {ColorPoint{0, 1, 0.9f, 0.7f}, ColorPoint{255, 1, 0.9f, 0.7f}};
    v.transferFunction.opacities = {OpacityPoint{0, 0}, OpacityPoint{118, 0}, OpacityPoint{120, 0.8f},
                                    OpacityPoint{122, 0}, OpacityPoint{255, 0}};
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            EXPECT_TRUE(sane(renderF(r, *d->store, v, m, tau))) << toString(m) << tau;
            EXPECT_TRUE(sane(renderF(r, *d->store, v, m, tau, false))) << toString(m) << tau;
        }
    RenderResult split = renderF(r, *d->store, v, Method::Split, 0.f, false);
    RenderResult nearest = renderF(r, *d->store, v, Method::Nearest, 0.f, false);
    RenderResult linear = renderF(r, *d->store, v, Method::Linear, 0.f, false);
    for (std::size_t i = 3; i < split.image.rgbaF.size(); i += 4)
        ASSERT_NEAR(split.image.rgbaF[i], nearest.image.rgbaF[i], 1e-5f) << i;
    const std::size_t centre = (24 * 48 + 24) * 4 + 3;
    // The 120 shell has outer radius 0.62 * 24 voxels; the 80 shell reaches 0.77 * 24.
    // Linear's samples sit at each pixel's own depth (RenderOptions::linearJitter), so which
    // pixels' samples miss the spike varies from pixel to pixel: its 5x5 pixels at the centre,
    // on average, see it.
    float linearCentre = 0.f;
    for (int y = 22; y < 27; ++y)
        for (int x = 22; x < 27; ++x) linearCentre += linear.image.rgbaF[std::size_t(y * 48 + x) * 4 + 3] / 25.f;
    EXPECT_GT(linearCentre, 0.3f);
    for (const RenderResult* res : {&split, &nearest, &linear}) {
        if (res != &linear) {
            EXPECT_GT(res->image.rgbaF[centre], 0.3f);
        }
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x) {
                float rx = float(x) + 0.5f - 24.f, ry = float(y) + 0.5f - 24.f;
                float rad = std::sqrt(rx * rx + ry * ry);
                if (rad > 0.62f * 24.f + 1.5f) {
                    ASSERT_EQ(res->image.rgbaF[std::size_t(y * 48 + x) * 4 + 3], 0.f) << x << "," << y;
                }
            }
    }
}

TEST(Stability, EmptyVolume) {
    auto d = buildFunction(info8(24, 20, 16), [](std::int64_t, std::int64_t, std::int64_t) { return std::uint16_t(0); });
    View v = perspectiveView(Vec3(12, -40, 8), Vec3(12, 10, 8), Vec3(0, 0, 1), 40.f, 32, 24);
    v.transferFunction.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{10, 0.f}, OpacityPoint{255, 1.f}};
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            RenderResult res = renderF(r, *d->store, v, m, tau);
            ASSERT_TRUE(sane(res));
            EXPECT_EQ(coverage(res, 0.f), 0) << toString(m) << " tau " << tau;
            EXPECT_EQ(res.stats.cutBytes, 0u) << "an invisible volume needs no brick";
        }
}

// Opacity 1 (capped at 1 - 1e-6 per voxel): every ray that enters the volume stops at once
// with alpha >= 0.99; rays that miss stay empty.
TEST(Stability, FullyOpaqueVolume) {
    auto d = buildFunction(info8(24, 20, 16), [](std::int64_t i, std::int64_t j, std::int64_t k) {
        return std::uint16_t((i * 7 + j * 3 + k) % 256);
    });
    View v = perspectiveView(Vec3(-20, -30, 30), Vec3(12, 10, 8), Vec3(0, 0, 1), 50.f, 40, 30);
    v.transferFunction = constantOpacity(1.f);
    std::vector<float> expected = analyticAlpha(v, d->store->volume(), 1.f - 1e-6f);
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            RenderResult res = renderF(r, *d->store, v, m, tau);
            ASSERT_TRUE(sane(res));
            EXPECT_EQ(countHoles(res, expected), 0) << toString(m) << " tau " << tau;
        }
}

// A constant volume and a one-voxel checkerboard: central differences are zero everywhere, the
// split fit has no gradient. Every method must fall back to unshaded (ambient) colour, finite,
// and the constant volume must look the same under all three.
TEST(Stability, DegenerateGradients) {
    auto flat = buildFunction(info8(24, 24, 24), [](std::int64_t, std::int64_t, std::int64_t) { return std::uint16_t(128); });
    auto checker = buildFunction(info8(24, 24, 24), [](std::int64_t i, std::int64_t j, std::int64_t k) {
        return std::uint16_t((i + j + k) % 2 ? 200 : 60);
    });
    View v = perspectiveView(Vec3(-20, -30, 30), Vec3(12, 12, 12), Vec3(0, 0, 1), 50.f, 32, 24);
    v.transferFunction = constantOpacity(0.1f);
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            ASSERT_TRUE(sane(renderF(r, *checker->store, v, m, tau))) << toString(m) << tau;
            ASSERT_TRUE(sane(renderF(r, *flat->store, v, m, tau))) << toString(m) << tau;
        }
    RenderResult ref = renderF(r, *flat->store, v, Method::Split, 0.f);
    for (Method m : kMethods)
        for (float tau : kTaus) {
            RenderResult res = renderF(r, *flat->store, v, m, tau);
            float worst = 0.f;
            for (std::size_t i = 0; i < res.image.rgbaF.size(); ++i)
                worst = std::max(worst, std::fabs(res.image.rgbaF[i] - ref.image.rgbaF[i]));
            EXPECT_LE(worst, 1e-3f) << toString(m) << " tau " << tau;
        }
}

} // namespace
} // namespace svr::stability
