#include "phantoms/solids.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace svr::phantoms {

namespace {

// Every voxel of the row, tested one by one with the point test.
std::vector<bool> bruteRow(const Solid& s, double yc, double zc, std::int64_t width) {
    std::vector<bool> in(static_cast<std::size_t>(width));
    for (std::int64_t x = 0; x < width; ++x)
        in[std::size_t(x)] = contains(s, {double(x) + 0.5, yc, zc});
    return in;
}

std::vector<bool> runRow(const Solid& s, double yc, double zc, std::int64_t width) {
    Runs runs;
    rowRuns(s, yc, zc, width, runs);
    std::vector<bool> in(static_cast<std::size_t>(width));
    for (int r = 0; r < runs.count; ++r) {
        EXPECT_LT(runs.begin[r], runs.end[r]);
        if (r) {
            EXPECT_LT(runs.end[r - 1], runs.begin[r]) << "runs must be sorted and apart";
        }
        for (std::int64_t x = runs.begin[r]; x < runs.end[r]; ++x)
            in[std::size_t(x)] = true;
    }
    return in;
}

} // namespace

TEST(Solids, QuadraticSpans) {
    Spans s = quadraticBelowZero(1, 0, -4); // x^2 < 4
    ASSERT_EQ(s.count, 1);
    EXPECT_DOUBLE_EQ(s.lo[0], -2);
    EXPECT_DOUBLE_EQ(s.hi[0], 2);
    EXPECT_EQ(quadraticBelowZero(1, 0, 4).count, 0);
    s = quadraticBelowZero(-1, 0, 1); // 1 - x^2 < 0: outside the roots
    ASSERT_EQ(s.count, 2);
    EXPECT_DOUBLE_EQ(s.hi[0], -1);
    EXPECT_DOUBLE_EQ(s.lo[1], 1);
    s = quadraticBelowZero(0, 2, -6); // 2x - 6 < 0
    ASSERT_EQ(s.count, 1);
    EXPECT_DOUBLE_EQ(s.hi[0], 3);
    EXPECT_EQ(quadraticBelowZero(0, 0, -1).count, 1); // always
    EXPECT_EQ(quadraticBelowZero(0, 0, 1).count, 0);  // never
}

TEST(Solids, SubtractAndIntersect) {
    Spans a = quadraticBelowZero(1, 0, -16); // (-4, 4)
    Spans b = quadraticBelowZero(1, 0, -1);  // (-1, 1)
    Spans ring = subtract(a, b);
    ASSERT_EQ(ring.count, 2);
    EXPECT_DOUBLE_EQ(ring.hi[0], -1);
    EXPECT_DOUBLE_EQ(ring.lo[1], 1);
    Spans c = quadraticBelowZero(1, -6, 8); // (2, 4)
    Spans both = intersect(ring, c);
    ASSERT_EQ(both.count, 1);
    EXPECT_DOUBLE_EQ(both.lo[0], 2);
    Runs runs;
    toRuns(both, 100, runs); // centres 2.5 and 3.5
    ASSERT_EQ(runs.count, 1);
    EXPECT_EQ(runs.begin[0], 2);
    EXPECT_EQ(runs.end[0], 4);
}

TEST(Solids, RowRunsMatchThePointTest) {
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> pos(8, 56), size(1.5, 14), ang(0, 360);
    const std::int64_t width = 64;
    int inside = 0, mismatches = 0, voxels = 0;
    for (int trial = 0; trial < 300; ++trial) {
        D3 c{pos(rng), pos(rng), pos(rng)};
        Rot rot = eulerRot(ang(rng), ang(rng), ang(rng));
        Solid s;
        switch (trial % 7) {
        case 0:
            s = makeEllipsoid(c, {size(rng), size(rng), size(rng)}, rot, 1);
            break;
        case 1:
            s = makeEllipsoid(c, {size(rng), size(rng), size(rng)}, rot, 1, 0.6);
            break;
        case 2:
            s = makeBox(c, {size(rng), size(rng), size(rng)}, rot, 1);
            break;
        case 3:
            s = makeCylinder(c, size(rng), size(rng), rot, 1);
            break;
        case 4:
            s = makeCylinder(c, 8, size(rng), rot, 1, 6.5);
            break; // a tube
        case 5:
            s = makeCone(c, size(rng), size(rng), rot, 1);
            break;
        default:
            s = makeTorus(c, 9, 3, rot, 1);
            break; // oblique rows: voxel by voxel
        }
        for (int row = 0; row < 12; ++row) {
            // Rows through the solid's bounds, so most of them meet it.
            std::uniform_real_distribution<double> ys(s.boxLo.y, s.boxHi.y),
                zs(s.boxLo.z, s.boxHi.z);
            double yc = std::floor(ys(rng)) + 0.5, zc = std::floor(zs(rng)) + 0.5;
            auto brute = bruteRow(s, yc, zc, width);
            auto fast = runRow(s, yc, zc, width);
            for (std::size_t x = 0; x < brute.size(); ++x) {
                inside += brute[x];
                mismatches += brute[x] != fast[x];
                ++voxels;
            }
        }
    }
    EXPECT_GT(inside, voxels / 20); // the test saw solids, not only empty rows
    // Only voxel centres within rounding of a surface may disagree.
    EXPECT_LE(mismatches, 2) << "of " << voxels;
}

TEST(Solids, TorusAcrossItsAxisIsSolvedExactly) {
    // Axis in the y-z plane: rows along x are perpendicular to it, and the annulus is analytic.
    Solid ring = makeTorus({32, 32, 32}, 12, 4, axisRot({0, 0.6, 0.8}), 1);
    int mismatches = 0, inside = 0;
    for (int y = 0; y < 64; ++y)
        for (int z = 0; z < 64; ++z) {
            auto brute = bruteRow(ring, y + 0.5, z + 0.5, 64);
            auto fast = runRow(ring, y + 0.5, z + 0.5, 64);
            for (std::size_t x = 0; x < 64; ++x) {
                inside += brute[x];
                mismatches += brute[x] != fast[x];
            }
        }
    EXPECT_GT(inside, 1000);
    EXPECT_LE(mismatches, 2);
}

TEST(Solids, BoundsHoldTheSolid) {
    Solid s = makeBox({30, 30, 30}, {10, 2, 5}, eulerRot(20, 40, 60), 1);
    for (int x = 0; x < 64; ++x)
        for (int y = 0; y < 64; ++y)
            for (int z = 0; z < 64; ++z) {
                D3 p{x + 0.5, y + 0.5, z + 0.5};
                if (!contains(s, p)) continue;
                ASSERT_GE(p.x, s.boxLo.x);
                ASSERT_LE(p.x, s.boxHi.x);
                ASSERT_GE(p.y, s.boxLo.y);
                ASSERT_LE(p.y, s.boxHi.y);
                ASSERT_GE(p.z, s.boxLo.z);
                ASSERT_LE(p.z, s.boxHi.z);
            }
}

TEST(Solids, RowsAlongTheAxisOfACylinder) {
    // b has no radial part: the row is all in or all out.
    Solid rod = makeCylinder({32, 20.5, 20.5}, 0.5, 10, axisRot({1, 0, 0}), 1);
    Runs runs;
    rowRuns(rod, 20.5, 20.5, 64, runs);
    ASSERT_EQ(runs.count, 1);
    EXPECT_EQ(runs.begin[0], 22);
    EXPECT_EQ(runs.end[0], 42);
    rowRuns(rod, 21.5, 20.5, 64, runs);
    EXPECT_EQ(runs.count, 0);
}

} // namespace svr::phantoms
