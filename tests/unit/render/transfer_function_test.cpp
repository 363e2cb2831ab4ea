// Transfer-function tables: opacity units, real-unit and relative points, labels, the range test.
#include <gtest/gtest.h>

#include <cmath>

#include "render/presets.h"
#include "render/transfer_function.h"

namespace svr {
namespace {

TEST(TransferFunction, OpacityIsPerLevel0VoxelOfTheSmallestSpacing) {
    VolumeInfo v;
    v.spacing = {0.5, 2.0, 1.0};
    TransferFunctionSpec s;
    s.opacities = {OpacityPoint{0, 0.5f}, OpacityPoint{255, 0.5f}};
    TransferFunction tf(s, v, 0, 255);
    EXPECT_EQ(tf.entries().size(), 256u);
    // Half a millimetre (one smallest voxel) has opacity 0.5.
    float sigma = tf.view().lookup(10.f).sigma;
    EXPECT_NEAR(1.0 - std::exp(-sigma * 0.5), 0.5, 1e-6);
}

TEST(TransferFunction, RealUnitsGoThroughTheValueMapping) {
    VolumeInfo v;
    v.storedBits = 16;
    v.mapping.intercept = -32768; // int16 CT: stored = HU + 32768
    v.mapping.unit = "HU";
    TransferFunctionSpec s;
    s.colors = {ColorPoint{-1000, 0, 0, 0}, ColorPoint{1000, 1, 1, 1}};
    s.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{1000, 1.f}};
    TransferFunction tf(s, v, 31768, 33768); // -1000 .. 1000 HU
    EXPECT_EQ(tf.entries().size(), 2001u);
    TransferFunctionView view = tf.view();
    EXPECT_NEAR(view.lookup(32768.f).r, 0.5f, 1e-3f);     // 0 HU
    EXPECT_EQ(view.lookup(32000.f).sigma, 0.f);           // below 0 HU: transparent
    EXPECT_GT(view.lookup(33000.f).sigma, 0.f);
    EXPECT_FALSE(tf.anyOpaque(31768, 32768));
    EXPECT_TRUE(tf.anyOpaque(32760, 32800));
    EXPECT_TRUE(tf.anyOpaque(31768, 33768));
}

TEST(TransferFunction, SixteenBitTablesHaveAtMost4096Entries) {
    VolumeInfo v;
    v.storedBits = 16;
    TransferFunction tf(presetTransferFunction("mri"), v, 0, 65535);
    EXPECT_EQ(tf.entries().size(), 4096u);
    EXPECT_EQ(tf.view().index(65535.f), 4095);
    EXPECT_EQ(tf.view().index(-5.f), 0);
    EXPECT_EQ(tf.view().index(NAN), 0);
}

TEST(TransferFunction, RelativePointsSpanTheDisplayWindowWhenKnown) {
    VolumeInfo v;
    v.window = ValueWindow{120.0, 160.0};
    TransferFunctionSpec s;
    s.relative = true;
    s.colors = {ColorPoint{0, 0, 0, 0}, ColorPoint{1, 1, 1, 1}};
    TransferFunction tf(s, v, 100, 200);
    EXPECT_NEAR(tf.view().lookup(140.f).g, 0.5f, 1e-6f);
    EXPECT_NEAR(tf.view().lookup(110.f).g, 0.f, 1e-6f); // below the window: its first point
    EXPECT_NEAR(tf.view().lookup(180.f).g, 1.f, 1e-6f); // above it: its last
    // The same curves in real units give the same table.
    TransferFunctionSpec absolute = absoluteSpec(s, v, 100, 200);
    EXPECT_FALSE(absolute.relative);
    EXPECT_DOUBLE_EQ(absolute.colors[0].x, 120.0);
    EXPECT_DOUBLE_EQ(absolute.colors[1].x, 160.0);
    TransferFunction same(absolute, v, 100, 200);
    for (float x : {100.f, 125.f, 140.f, 155.f, 200.f})
        EXPECT_NEAR(same.view().lookup(x).g, tf.view().lookup(x).g, 1e-6f) << x;
}

TEST(TransferFunction, RelativePointsSpanTheDataRange) {
    VolumeInfo v;
    TransferFunctionSpec s;
    s.relative = true;
    s.colors = {ColorPoint{0, 0, 0, 0}, ColorPoint{1, 1, 1, 1}};
    TransferFunction tf(s, v, 100, 200);
    EXPECT_NEAR(tf.view().lookup(150.f).g, 0.5f, 1e-6f);
    EXPECT_NEAR(tf.view().lookup(200.f).g, 1.f, 1e-6f);
}

TEST(TransferFunction, LabelsGetTheirOwnColourAndLabelZeroIsClear) {
    VolumeInfo v;
    v.kind = VolumeKind::Label;
    v.labels.push_back(LabelInfo{3, "three", {{0, 255, 0, 255}}});
    TransferFunctionSpec s;
    s.labels = {LabelColor{2, 1.f, 0.f, 0.f, 0.25f}};
    s.labelOpacity = 0.5f;
    TransferFunction tf(s, v, 0, 5);
    TransferFunctionView t = tf.view();
    EXPECT_EQ(t.lookup(0.f).sigma, 0.f);
    EXPECT_EQ(t.lookup(2.f).r, 1.f);
    EXPECT_NEAR(1.f - std::exp(-t.lookup(2.f).sigma), 0.25f, 1e-5f);
    EXPECT_EQ(t.lookup(3.f).g, 1.f);
    EXPECT_GT(t.lookup(4.f).sigma, 0.f);
    EXPECT_FALSE(tf.anyOpaque(0, 0));
    EXPECT_TRUE(tf.anyOpaque(0, 1));
}

TEST(TransferFunction, SpikePresetIsZeroAwayFromTheSpike) {
    VolumeInfo v;
    v.storedBits = 16;
    v.mapping.intercept = -32768;
    v.mapping.unit = "HU";
    TransferFunction tf(presetTransferFunction("ct-spike"), v, 31744, 35754);
    EXPECT_FALSE(tf.anyOpaque(31744, 32768 + 250));
    EXPECT_TRUE(tf.anyOpaque(32768 + 250, 32768 + 350));
    EXPECT_FALSE(tf.anyOpaque(32768 + 320, 35754));
}

} // namespace
} // namespace svr
