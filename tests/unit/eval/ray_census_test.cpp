// The ray census on a small label volume: each pixel's cone holds the labels its ray meets
// (widened by the radius), so level-0 nearest renders have no false colour, while trilinear
// interpolation of label values invents labels in between, which the metric counts.
#include <gtest/gtest.h>

#include "eval/false_colour.h"
#include "eval/ray_census.h"
#include "render/cpu_renderer.h"
#include "render_test_util.h"

namespace svr::eval {
namespace {

using test::MemoryProvider;
using test::MemoryVolume;

// Label 1 for x < 8, label 9 for x >= 8, in a 16^3 volume; labels 2..8 exist in the TF (each
// its own colour) but not in the data.
MemoryVolume twoLabels() {
    MemoryVolume v;
    v.info = test::scalarInfo(16, 16, 16);
    v.info.kind = VolumeKind::Label;
    v.brickEdge = 8;
    v.value = [](int i, int, int) { return std::uint16_t(i < 8 ? 1 : 9); };
    return v;
}

TransferFunctionSpec palette() {
    TransferFunctionSpec s;
    const float colours[10][3] = {{0, 0, 0},     {1, 0.1f, 0.1f}, {0.1f, 1, 0.1f}, {0.1f, 0.1f, 1},
                                  {1, 1, 0.1f},  {0.1f, 1, 1},    {1, 0.1f, 1},    {0.5f, 0.9f, 0.2f},
                                  {0.2f, 0.5f, 0.9f}, {0.9f, 0.5f, 0.1f}};
    for (std::uint32_t l = 1; l < 10; ++l)
        s.labels.push_back(LabelColor{l, colours[l][0], colours[l][1], colours[l][2], 0.9f});
    return s;
}

View frontView() {
    // Orthographic, looking along +y through the whole volume.
    View v = test::orthographicView(Vec3(8.f, -30.f, 8.f), Vec3(8.f, 8.f, 8.f), Vec3(0.f, 0.f, 1.f), 8.f,
                             64, 64);
    v.transferFunction = palette();
    return v;
}

TEST(RayCensus, ConesHoldTheLabelsAlongTheRay) {
    MemoryProvider p(twoLabels());
    View v = frontView();
    RayCensus census = RayCensus::take(p, v, 1);
    EXPECT_TRUE(census.labels());
    CensusCones c0 = census.cones(0);
    ASSERT_EQ(c0.coneOfPixel.size(), 64u * 64u);
    // Pixel columns left of x = 8 see label 1 only, right of it label 9 only.
    const std::int32_t left = c0.coneOfPixel[32 * 64 + 10], right = c0.coneOfPixel[32 * 64 + 54];
    ASSERT_GE(left, 0);
    ASSERT_GE(right, 0);
    EXPECT_NE(left, right);
    EXPECT_TRUE(c0.cones[std::size_t(left)].contains(Rgb{1.f, 0.1f, 0.1f}));
    EXPECT_FALSE(c0.cones[std::size_t(left)].contains(Rgb{0.9f, 0.5f, 0.1f}));
    EXPECT_TRUE(c0.cones[std::size_t(right)].contains(Rgb{0.9f, 0.5f, 0.1f}));
    // Widened by a radius across the boundary, the pixel next to it holds both.
    CensusCones c2 = census.cones(2);
    const ColourCone& edge = c2.cones[std::size_t(c2.coneOfPixel[32 * 64 + 31])];
    EXPECT_TRUE(edge.contains(Rgb{1.f, 0.1f, 0.1f}));
    EXPECT_TRUE(edge.contains(Rgb{0.9f, 0.5f, 0.1f}));
    // Outside the volume the ray meets nothing.
    View wide = v;
    wide.camera.parallelScale = 16.f;
    CensusCones cw = RayCensus::take(p, wide, 1).cones(0);
    EXPECT_EQ(cw.coneOfPixel[0], -1);
}

TEST(RayCensus, LinearLabelsInventColoursNearestDoesNot) {
    MemoryProvider p(twoLabels());
    View v = frontView();
    CpuRenderer renderer(1);
    RenderOptions o;
    o.floatImage = true;
    CensusCones cones = RayCensus::take(p, v, 1).cones(1);
    View nearest = v, linear = v;
    nearest.method = Method::Nearest;
    linear.method = Method::Linear;
    nearest.tolerance = linear.tolerance = 0.f;
    RenderResult n = renderer.render(p, nearest, o), l = renderer.render(p, linear, o);
    FalseColourResult fn = falseColour(n.image.rgbaF.data(), 64, 64, cones.coneOfPixel, cones.cones);
    FalseColourResult fl = falseColour(l.image.rgbaF.data(), 64, 64, cones.coneOfPixel, cones.cones);
    EXPECT_GT(fn.pixels, 1000);
    EXPECT_EQ(fn.falsePixels, 0);
    EXPECT_GT(fl.falsePixels, 0);
}

TEST(RayCensus, ScalarConesFollowTheValueRange) {
    MemoryVolume v;
    v.info = test::scalarInfo(16, 16, 16);
    v.brickEdge = 8;
    v.value = [](int i, int, int) { return std::uint16_t(i < 8 ? 40 : 200); };
    MemoryProvider p(v);
    View view = frontView();
    view.transferFunction = test::constantOpacity(0.5f); // red at 0 to blue at 255
    CensusCones c = RayCensus::take(p, view, 1).cones(0);
    const ColourCone& left = c.cones[std::size_t(c.coneOfPixel[32 * 64 + 10])];
    const ColourCone& right = c.cones[std::size_t(c.coneOfPixel[32 * 64 + 54])];
    float t40 = 40.f / 255.f, t200 = 200.f / 255.f;
    EXPECT_TRUE(left.contains(Rgb{1.f - t40, 0.f, t40}, 1e-3f));
    EXPECT_FALSE(left.contains(Rgb{1.f - t200, 0.f, t200}, 1e-3f));
    EXPECT_TRUE(right.contains(Rgb{1.f - t200, 0.f, t200}, 1e-3f));
    // Green never occurs on a red-to-blue map.
    EXPECT_FALSE(right.contains(Rgb{0.f, 1.f, 0.f}, 1e-3f));
}

} // namespace
} // namespace svr::eval
