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

TEST(SplitVoxelCodec, UniformVoxelsHaveNoPlane) {
    SplitVoxel v = makeSplitVoxel(7, 7, Vec3(0, 0, 1), 0.3f);
    EXPECT_TRUE(v.uniform());
    EXPECT_EQ(v.plane, 0u);
    EXPECT_FALSE(makeSplitVoxel(7, 9, Vec3(0, 0, 1), 0.3f).uniform());
}

} // namespace svr
