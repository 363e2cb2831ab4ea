// Stability where the geometry is degenerate (SPEC §9): rays along brick faces and through
// brick corners, rays parallel to split planes, planes through voxel corners and edges, the
// camera inside the volume and inside a brick, extreme magnification, anisotropic spacing.
// Expectation in every case: finite images, and with a constant-opacity TF every pixel's alpha
// equals the analytic 1 - exp(-sigma L) for all three methods at every tau (no hole, no crack,
// no double counting), since only the path length through the volume matters then.
#include "stability_util.h"

namespace svr::stability {
namespace {

std::uint16_t noise(std::int64_t i, std::int64_t j, std::int64_t k) {
    std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^
                      std::uint32_t(k) * 83492791u;
    return std::uint16_t(1 + (h >> 7) % 250);
}

void expectNoHoles(BrickProvider& p, View v, const std::string& what, float a = 0.08f) {
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    v.transferFunction = constantOpacity(a);
    std::vector<float> expected = analyticAlpha(v, p.volume(), a);
    float maxExpected = *std::max_element(expected.begin(), expected.end());
    ASSERT_GT(maxExpected, 0.05f) << what << ": the view must see the volume";
    for (Method m : kMethods)
        for (float tau : kTaus) {
            RenderResult res = renderF(r, p, v, m, tau);
            EXPECT_TRUE(sane(res)) << what << " " << toString(m) << " tau " << tau;
            EXPECT_EQ(countHoles(res, expected), 0) << what << " " << toString(m) << " tau " << tau;
        }
}

TEST(Stability, RaysAlongBrickFacesAndThroughBrickCorners) {
    auto d = buildFunction(info8(32, 32, 32), noise);
    // 5x5 orthographic pixels whose centres land on x, y = 0, 8, 16, 24, 32: brick faces,
    // brick edges and, where both are, brick corners.
    expectNoHoles(*d->store, orthographicView(Vec3(16, 16, -40), Vec3(16, 16, 16), Vec3(0, 1, 0), 20.f, 5, 5),
                  "axis rays on brick faces");
    expectNoHoles(*d->store, orthographicView(Vec3(16, -40, 16), Vec3(16, 16, 16), Vec3(0, 0, 1), 20.f, 5, 5),
                  "axis rays on brick faces (y)");
    // The centre pixel of an odd-sized perspective view runs along the main diagonal, through
    // every brick corner (8k, 8k, 8k).
    expectNoHoles(*d->store, perspectiveView(Vec3(-20, -20, -20), Vec3(16, 16, 16), Vec3(0, 0, 1), 40.f, 33, 33),
                  "diagonal through brick corners");
}

TEST(Stability, CameraInsideTheVolumeAndInsideABrick) {
    auto d = buildFunction(info8(32, 32, 32), noise);
    const Vec3 eye(12.5f, 13.25f, 11.75f); // inside brick (1, 1, 1) of edge 8
    const Vec3 dirs[] = {Vec3(1, 0, 0), Vec3(-1, 0, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Vec3(0.3f, 0.2f, 1),
                         Vec3(0.1f, 0.2f, -1)};
    for (const Vec3& dir : dirs) {
        Vec3 up = std::fabs(dir.z) > 0.9f ? Vec3(0, 1, 0) : Vec3(0, 0, 1);
        expectNoHoles(*d->store, perspectiveView(eye, eye + dir * 10.f, up, 100.f, 24, 18), "inside");
    }
    // On a brick corner exactly.
    expectNoHoles(*d->store, perspectiveView(Vec3(8, 8, 8), Vec3(20, 17, 15), Vec3(0, 0, 1), 90.f, 24, 18),
                  "eye on a brick corner");
}

TEST(Stability, ExtremeMagnification) {
    auto d = buildFunction(info8(32, 32, 32), noise);
    for (float angle : {0.5f, 0.01f, 1e-4f})
        expectNoHoles(*d->store, perspectiveView(Vec3(16.3f, -60, 16.7f), Vec3(16.3f, 16, 16.7f), Vec3(0, 0, 1), angle, 16, 12),
                      "magnified " + std::to_string(angle));
}

// Two materials split by x = 13 (inside a level-1 voxel), so coarse split voxels hold planes
// that axis-aligned rays run exactly parallel to.
TEST(Stability, RaysParallelToSplitPlanes) {
    auto d = buildFunction(info8(32, 32, 32), [](std::int64_t i, std::int64_t, std::int64_t) {
        return std::uint16_t(i < 13 ? 60 : 200);
    });
    expectNoHoles(*d->store, orthographicView(Vec3(16, -40, 16), Vec3(16, 16, 16), Vec3(0, 0, 1), 17.f, 40, 40),
                  "rays along y, parallel to x = 13");
    expectNoHoles(*d->store, orthographicView(Vec3(16, 16, 60), Vec3(16, 16, 16), Vec3(0, 1, 0), 17.f, 40, 40),
                  "rays along z, parallel to x = 13");
    // Pixels whose rays lie exactly in the plane x = 13 (a 2-pixel-wide view centred there).
    expectNoHoles(*d->store, orthographicView(Vec3(13, -40, 16), Vec3(13, 16, 16), Vec3(0, 0, 1), 1.f, 2, 8),
                  "rays in the plane");
}

// x + y + z = 24 passes through voxel corners, x + y = 16 along voxel edges.
TEST(Stability, PlanesThroughVoxelCornersAndEdges) {
    auto corners = buildFunction(info8(32, 32, 32), [](std::int64_t i, std::int64_t j, std::int64_t k) {
        return std::uint16_t(i + j + k < 24 ? 60 : 200);
    });
    auto edges = buildFunction(info8(32, 32, 32), [](std::int64_t i, std::int64_t j, std::int64_t) {
        return std::uint16_t(i + j < 16 ? 60 : 200);
    });
    for (auto* d : {corners.get(), edges.get()}) {
        expectNoHoles(*d->store, orthographicView(Vec3(-30, -30, -30), Vec3(16, 16, 16), Vec3(0, 0, 1), 30.f, 31, 31),
                      "along the normal (1,1,1)");
        expectNoHoles(*d->store, orthographicView(Vec3(56, -24, 16), Vec3(16, 16, 16), Vec3(0, 0, 1), 30.f, 31, 31),
                      "parallel to x + y = c");
    }
}

// Spacing 1 x 1 x 3 mm: a sphere of radius 12 mm must look round from the side. Drawn as if
// the spacing were isotropic it would be an ellipse three times as tall, about 100% wrong.
TEST(Stability, AnisotropicSpacingKeepsShapes) {
    const double r = 12.0;
    auto d = buildFunction(info8(32, 32, 11, {1.0, 1.0, 3.0}), [r](std::int64_t i, std::int64_t j, std::int64_t k) {
        double x = double(i) + 0.5 - 16, y = double(j) + 0.5 - 16, z = (double(k) + 0.5) * 3.0 - 16.5;
        return std::uint16_t(x * x + y * y + z * z < r * r ? 200 : 0);
    });
    View v = orthographicView(Vec3(-40, 16, 16.5f), Vec3(16, 16, 16.5f), Vec3(0, 0, 1), 18.f, 72, 72);
    v.transferFunction.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{100, 0.f}, OpacityPoint{101, 0.95f},
                                    OpacityPoint{255, 0.95f}};
    v.transferFunction.colors = {ColorPoint{0, 1, 1, 1}, ColorPoint{255, 1, 1, 1}};
    auto rendererOwner = makeTestRenderer();
    Renderer& renderer = *rendererOwner;
    // The analytic disk: pixel size 36 mm / 72.
    std::int64_t disk = 0;
    std::vector<bool> inside(72 * 72);
    for (int y = 0; y < 72; ++y)
        for (int x = 0; x < 72; ++x) {
            double u = (x + 0.5) / 72 * 36 - 18, w = (y + 0.5) / 72 * 36 - 18;
            inside[std::size_t(y) * 72 + x] = u * u + w * w < r * r;
            disk += inside[std::size_t(y) * 72 + x];
        }
    for (Method m : kMethods)
        for (float tau : {0.f, 1.f}) {
            RenderResult res = renderF(renderer, *d->store, v, m, tau);
            ASSERT_TRUE(sane(res));
            std::int64_t wrong = 0;
            for (std::size_t i = 0; i < inside.size(); ++i)
                wrong += (res.image.rgbaF[4 * i + 3] > 0.5f) != inside[i];
            EXPECT_LT(double(wrong) / double(disk), 0.15) << toString(m) << " tau " << tau;
        }
}

// Brick borders must not show in the lighting: at level 0 a lit, smooth ball looks the same
// whatever the brick edge, for nearest (its central differences reach into the neighbours
// through the apron the store serves) and split (its uniform voxels' normals likewise). With
// one-sided differences at the borders of the 8-voxel bricks their normals turn, and the
// pictures differ there by tenths.
TEST(Stability, LightingAtLevelZeroDoesNotDependOnTheBrickEdge) {
    auto ball = [](std::int64_t i, std::int64_t j, std::int64_t k) {
        const double x = double(i) - 19.3, y = double(j) - 17.6, z = double(k) - 18.1;
        return std::uint16_t(std::clamp(250.0 - 12.0 * std::sqrt(x * x + y * y + z * z), 0.0, 250.0));
    };
    const VolumeInfo info = info8(40, 36, 38, {1.0, 1.2, 0.9});
    auto small = buildFunction(info, ball, 8), large = buildFunction(info, ball, 16);
    View v = perspectiveView(Vec3(-25, -30, 60), Vec3(20, 21, 17), Vec3(0, 0, 1), 40.f, 64, 56);
    v.transferFunction.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{110, 0.f}, OpacityPoint{130, 0.9f},
                                    OpacityPoint{255, 0.9f}};
    v.transferFunction.colors = {ColorPoint{0, 1, 1, 1}, ColorPoint{255, 1, 1, 1}};
    // A renderer per brick size: the CUDA backend's pool slots are made for one.
    auto smallRenderer = makeTestRenderer(), largeRenderer = makeTestRenderer();
    for (Method m : {Method::Split, Method::Nearest}) {
        const RenderResult a = renderF(*smallRenderer, *small->store, v, m, 0.f);
        const RenderResult b = renderF(*largeRenderer, *large->store, v, m, 0.f);
        ASSERT_TRUE(sane(a) && sane(b));
        ASSERT_GT(coverage(a), 200) << toString(m) << ": the view must see the ball";
        float worst = 0.f;
        for (std::size_t i = 0; i < a.image.rgbaF.size(); ++i)
            worst = std::max(worst, std::fabs(a.image.rgbaF[i] - b.image.rgbaF[i]));
        EXPECT_LE(worst, 1e-3f) << toString(m) << ": bricks of 8 against bricks of 16";
    }
}

} // namespace
} // namespace svr::stability
