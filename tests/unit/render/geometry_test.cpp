// Ray/box slabs and the voxel DDA: zero and negative-zero directions, axis-aligned and grazing
// rays, forward stepping, rays that miss.
#include <gtest/gtest.h>

#include "render/ray_caster.h"

namespace svr {
namespace {

CutNode leafNode(Vec3 lo, Vec3 hi, Vec3 gridOrigin, float cell) {
    CutNode n{};
    n.lo = lo;
    n.hi = hi;
    n.leaf = 1;
    n.slot = 0;
    n.gridOrigin = gridOrigin;
    n.cellSize = cell;
    return n;
}

// Walks the DDA and checks segments are contiguous, forward and cover [t0, t1].
std::vector<std::array<int, 3>> walk(const IndexRay& r, const CutNode& n, int edge, float t0,
                                     float t1, float& covered) {
    VoxelDda dda;
    dda.init(r, n, edge, t0, t1);
    std::vector<std::array<int, 3>> cells;
    int c[3];
    float ta, tb, last = t0;
    covered = 0.f;
    while (dda.next(r, c, ta, tb)) {
        EXPECT_GE(ta, last - 1e-4f);
        EXPECT_GT(tb, ta);
        covered += tb - ta;
        last = tb;
        cells.push_back({c[0], c[1], c[2]});
    }
    return cells;
}

TEST(Geometry, ZeroAndNegativeZeroDirectionsAreHalfOpen) {
    Box b{Vec3(0.f), Vec3(4.f)};
    for (float zero : {0.f, -0.f}) {
        IndexRay r = IndexRay::make(Vec3(2.f, zero, 0.5f), Vec3(zero, zero, 1.f), Vec3(1.f));
        EXPECT_EQ(r.zeroMask, 3);
        EXPECT_EQ(r.signMask, 0);
        float t0 = -kInfinity, t1 = kInfinity;
        ASSERT_TRUE(clipToBox(r, b, t0, t1));
        EXPECT_FLOAT_EQ(t0, -0.5f);
        EXPECT_FLOAT_EQ(t1, 3.5f);
        EXPECT_FALSE(std::isnan(t0) || std::isnan(t1));
    }
    // On the upper face along a zero axis: outside (the neighbour owns it).
    IndexRay r = IndexRay::make(Vec3(4.f, 1.f, -1.f), Vec3(0.f, 0.f, 1.f), Vec3(1.f));
    float t0 = 0.f, t1 = kInfinity;
    EXPECT_FALSE(clipToBox(r, b, t0, t1));
    Box next{Vec3(4.f, 0.f, 0.f), Vec3(8.f, 4.f, 4.f)};
    t0 = 0.f;
    t1 = kInfinity;
    EXPECT_TRUE(clipToBox(r, next, t0, t1));
}

TEST(Geometry, RaysThatMiss) {
    Box b{Vec3(0.f), Vec3(4.f)};
    float t0 = 0.f, t1 = kInfinity;
    IndexRay away = IndexRay::make(Vec3(-1.f, 2.f, 2.f), Vec3(-1.f, 0.f, 0.f), Vec3(1.f));
    EXPECT_FALSE(clipToBox(away, b, t0, t1));
    t0 = 0.f;
    t1 = kInfinity;
    IndexRay beside = IndexRay::make(Vec3(-1.f, 5.f, 2.f), normalize(Vec3(1.f, 0.01f, 0.f)), Vec3(1.f));
    EXPECT_FALSE(clipToBox(beside, b, t0, t1));
}

TEST(Geometry, AxisAlignedDdaVisitsEveryCellOnce) {
    CutNode n = leafNode(Vec3(0.f), Vec3(8.f), Vec3(0.f), 1.f);
    for (int axis = 0; axis < 3; ++axis)
        for (float sign : {1.f, -1.f}) {
            Vec3 d, o(3.5f);
            d[axis] = sign;
            o[axis] = sign > 0 ? -2.f : 10.f;
            IndexRay r = IndexRay::make(o, d, Vec3(1.f));
            float t0 = 0.f, t1 = kInfinity;
            ASSERT_TRUE(clipToBox(r, Box{n.lo, n.hi}, t0, t1));
            float covered;
            auto cells = walk(r, n, 8, t0, t1, covered);
            ASSERT_EQ(cells.size(), 8u);
            for (int i = 0; i < 8; ++i) {
                int expect = sign > 0 ? i : 7 - i;
                EXPECT_EQ(cells[std::size_t(i)][std::size_t(axis)], expect);
                EXPECT_EQ(cells[std::size_t(i)][std::size_t((axis + 1) % 3)], 3);
            }
            EXPECT_NEAR(covered, 8.f, 1e-5f);
        }
}

TEST(Geometry, DiagonalDdaSegmentsSumToTheChord) {
    CutNode n = leafNode(Vec3(0.f), Vec3(8.f), Vec3(0.f), 1.f);
    Vec3 d = normalize(Vec3(1.f, 0.7f, -0.3f));
    IndexRay r = IndexRay::make(Vec3(-1.f, 0.37f, 6.11f), d, Vec3(1.f)); // no edge crossings
    float t0 = 0.f, t1 = kInfinity;
    ASSERT_TRUE(clipToBox(r, Box{n.lo, n.hi}, t0, t1));
    float covered;
    auto cells = walk(r, n, 8, t0, t1, covered);
    EXPECT_NEAR(covered, t1 - t0, 1e-4f);
    for (std::size_t i = 1; i < cells.size(); ++i) { // face neighbours, one step each
        int steps = 0;
        for (int a = 0; a < 3; ++a) steps += std::abs(cells[i][std::size_t(a)] - cells[i - 1][std::size_t(a)]);
        EXPECT_EQ(steps, 1);
    }
}

TEST(Geometry, GrazingRayStaysFiniteAndCovers) {
    CutNode n = leafNode(Vec3(0.f), Vec3(8.f), Vec3(0.f), 1.f);
    Vec3 d = normalize(Vec3(1.f, 1e-7f, 0.f));
    IndexRay r = IndexRay::make(Vec3(-1.f, 4.f - 1e-6f, 2.5f), d, Vec3(1.f));
    float t0 = 0.f, t1 = kInfinity;
    ASSERT_TRUE(clipToBox(r, Box{n.lo, n.hi}, t0, t1));
    float covered;
    auto cells = walk(r, n, 8, t0, t1, covered);
    EXPECT_NEAR(covered, 8.f, 1e-4f);
    EXPECT_GE(cells.size(), 8u);
    EXPECT_LE(cells.size(), 9u);
}

TEST(Geometry, DdaInACoarseAncestorGridClipsToTheLeafBox) {
    // The leaf is the upper half along x of a brick whose data lives in a level-1 grid.
    CutNode n = leafNode(Vec3(8.f, 0.f, 0.f), Vec3(16.f, 8.f, 8.f), Vec3(0.f), 2.f);
    IndexRay r = IndexRay::make(Vec3(-1.f, 3.f, 3.f), Vec3(1.f, 0.f, 0.f), Vec3(1.f));
    float t0 = 0.f, t1 = kInfinity;
    ASSERT_TRUE(clipToBox(r, Box{n.lo, n.hi}, t0, t1));
    float covered;
    auto cells = walk(r, n, 8, t0, t1, covered);
    ASSERT_EQ(cells.size(), 4u);
    EXPECT_EQ(cells.front()[0], 4);
    EXPECT_EQ(cells.back()[0], 7);
    EXPECT_NEAR(covered, 8.f, 1e-5f);
}

TEST(Geometry, AnisotropicRayKeepsWorldDistance) {
    // 10 mm along x through voxels of 2.5 mm: 4 voxels, t in mm.
    Vec3 spacing(2.5f, 1.f, 0.5f);
    IndexRay r = IndexRay::make(Vec3(0.f, 1.f, 1.f), Vec3(1.f, 0.f, 0.f), Vec3(1.f) / spacing);
    float t0 = 0.f, t1 = kInfinity;
    ASSERT_TRUE(clipToBox(r, Box{Vec3(0.f), Vec3(4.f)}, t0, t1));
    EXPECT_FLOAT_EQ(t1 - t0, 10.f);
}

} // namespace
} // namespace svr
