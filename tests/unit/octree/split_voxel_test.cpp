#include "octree/split_voxel.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace svr {

// The precision promised in split_voxel.h, measured over random planes.
TEST(SplitVoxelCodec, NormalWithin0p15DegreeOffsetWithinAThousandth) {
    std::mt19937 rng(1);
    std::normal_distribution<float> gauss;
    std::uniform_real_distribution<float> offset(-kSplitOffsetRange, kSplitOffsetRange);
    double worstAngle = 0, worstOffset = 0;
    for (int i = 0; i < 200000; ++i) {
        Vec3 n = normalize(Vec3(gauss(rng), gauss(rng), gauss(rng)));
        if (length(n) == 0.f) continue;
        float d = offset(rng);
        std::uint32_t plane = encodePlane(n, d);
        Vec3 m = decodePlaneNormal(plane);
        double angle = std::acos(std::min(1.0, double(dot(n, m)))) * 180.0 / M_PI;
        worstAngle = std::max(worstAngle, angle);
        worstOffset = std::max(worstOffset, double(std::fabs(decodePlaneOffset(plane) - d)));
    }
    EXPECT_LT(worstAngle, 0.15);
    EXPECT_LT(worstOffset, 0.0009);
}

TEST(SplitVoxelCodec, AxisNormalsAndSignsSurvive) {
    const Vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (Vec3 n : axes) {
        Vec3 m = decodePlaneNormal(encodePlane(n, 0.f));
        EXPECT_GT(dot(n, m), 0.99999f) << n.x << " " << n.y << " " << n.z;
    }
    EXPECT_NEAR(decodePlaneOffset(encodePlane(Vec3(0, 0, 1), kSplitOffsetRange)), kSplitOffsetRange, 1e-6);
    EXPECT_NEAR(decodePlaneOffset(encodePlane(Vec3(0, 0, 1), -kSplitOffsetRange)), -kSplitOffsetRange, 1e-6);
}

// A uniform voxel's shading normal takes the whole word (16-bit octahedral coordinates):
// within 0.004 degree, unnormalised gradients welcome, never the word 0 ("no normal"), and the
// zero gradient is 0.
TEST(SplitVoxelCodec, UniformNormalWithin0p004DegreeAndNeverZero) {
    std::mt19937 rng(2);
    std::normal_distribution<float> gauss;
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
        Vec3 g = Vec3(gauss(rng), gauss(rng), gauss(rng)) * 37.f;
        if (!(length(g) > 0.f)) continue;
        const std::uint32_t word = encodeUniformNormal(g);
        ASSERT_NE(word, 0u);
        // the angle in double from the cross product: acos of a float dot cannot see 0.004 degree
        const Vec3 m = decodeUniformNormal(word);
        const double l = std::sqrt(double(g.x) * g.x + double(g.y) * g.y + double(g.z) * g.z);
        const double n[3] = {g.x / l, g.y / l, g.z / l};
        const double c[3] = {n[1] * m.z - n[2] * m.y, n[2] * m.x - n[0] * m.z, n[0] * m.y - n[1] * m.x};
        const double d = n[0] * m.x + n[1] * m.y + n[2] * m.z;
        worst = std::max(worst, std::atan2(std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]), d) * 180.0 / M_PI);
    }
    EXPECT_LT(worst, 0.004);
    const Vec3 axes[] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (Vec3 n : axes) {
        ASSERT_NE(encodeUniformNormal(n * 5.f), 0u) << n.x << " " << n.y << " " << n.z;
        EXPECT_GT(dot(n, decodeUniformNormal(encodeUniformNormal(n * 5.f))), 0.999999f);
    }
    EXPECT_EQ(encodeUniformNormal(Vec3(0.f)), 0u);
}

TEST(SplitVoxelCodec, UniformVoxelsHaveNoPlane) {
    SplitVoxel v = makeSplitVoxel(7, 7, Vec3(0, 0, 1), 0.3f);
    EXPECT_TRUE(v.uniform());
    EXPECT_EQ(v.plane, 0u);
    EXPECT_FALSE(makeSplitVoxel(7, 9, Vec3(0, 0, 1), 0.3f).uniform());
}

} // namespace svr
