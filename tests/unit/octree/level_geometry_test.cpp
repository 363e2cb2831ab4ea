#include "octree/level_geometry.h"

#include <gtest/gtest.h>

namespace svr {

TEST(LevelGeometry, HalvesUntilOneBrick) {
    LevelGeometry g = makeLevelGeometry({256, 256, 108}, 32);
    ASSERT_EQ(g.levelCount, 4); // 256 -> 128 -> 64 -> 32
    EXPECT_EQ(g.bricks[0][0], 8);
    EXPECT_EQ(g.bricks[0][2], 4);  // 108 / 32 rounded up
    EXPECT_EQ(g.voxels[1][2], 54);
    EXPECT_EQ(g.voxels[3][2], 14);
    EXPECT_EQ(g.brickCount(3), 1);
    EXPECT_TRUE(g.contains(0, 7, 7, 3));
    EXPECT_FALSE(g.contains(0, 8, 0, 0));
}

TEST(LevelGeometry, StatuesSizeAndTinyVolumes) {
    LevelGeometry g = makeLevelGeometry({1911, 1908, 1813}, 32);
    EXPECT_EQ(g.levelCount, 7);
    EXPECT_EQ(g.brickCount(0), 60 * 60 * 57);
    LevelGeometry one = makeLevelGeometry({1, 1, 1}, 32);
    EXPECT_EQ(one.levelCount, 1);
}

} // namespace svr
