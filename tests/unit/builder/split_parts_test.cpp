// splitParts: the F volume fraction and the part centroids of a split voxel, against an
// independent reference (adaptive octree subdivision of the cube, 2^-8 leaves at the plane).
#include "builder/split_fit.h"
#include "builder/split_fit_geometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace svr {
namespace {

struct Reference {
    double front = 0, frontX[3] = {0, 0, 0}, backX[3] = {0, 0, 0};
};

// Cells wholly on one side are integrated exactly; crossed cells are split down to `depth`.
void integrate(Vec3 n, double d, double cx, double cy, double cz, double h, int depth,
               Reference& ref) {
    const double s = double(n.x) * cx + double(n.y) * cy + double(n.z) * cz - d;
    const double support = 0.5 * h * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    const double volume = h * h * h;
    if (s > support || s < -support || depth == 0) {
        // A leaf the plane crosses is split linearly across its support (exact for axis planes,
        // where classifying leaf centres would err by up to half a layer of leaves).
        const double f = support > 0 ? std::clamp(0.5 + 0.5 * s / support, 0.0, 1.0) : (s > 0);
        ref.front += volume * f;
        ref.frontX[0] += volume * f * cx;
        ref.frontX[1] += volume * f * cy;
        ref.frontX[2] += volume * f * cz;
        ref.backX[0] += volume * (1 - f) * cx;
        ref.backX[1] += volume * (1 - f) * cy;
        ref.backX[2] += volume * (1 - f) * cz;
        return;
    }
    const double q = h / 4;
    for (int c = 0; c < 8; ++c)
        integrate(n, d, cx + ((c & 1) ? q : -q), cy + ((c & 2) ? q : -q), cz + ((c & 4) ? q : -q),
                  h / 2, depth - 1, ref);
}

SplitVoxel voxelFor(Vec3 n, float d) { return makeSplitVoxel(200, 10, n, d); }

Vec3 randomNormal(std::mt19937& rng) {
    std::normal_distribution<float> gauss;
    Vec3 n;
    do n = Vec3(gauss(rng), gauss(rng), gauss(rng));
    while (length(n) < 1e-3f);
    return normalize(n);
}

TEST(SplitParts, UniformVoxelIsAllFront) {
    SplitParts p = splitParts(makeUniformVoxel(42));
    EXPECT_EQ(p.frontFraction, 1.f);
    EXPECT_EQ(length(p.frontCentroid), 0.f);
    EXPECT_EQ(length(p.backCentroid), 0.f);
}

// Tolerance 1e-4 on fractions and centroids (centroids of parts above 1 %): the reference's own
// error is ~1e-6; the formula's comes from clamping normal components to 5e-5 (measured: 3e-6
// on fractions, 4e-5 on centroids).
TEST(SplitParts, MatchesSubdivisionReference) {
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> unit(-1.f, 1.f);
    double worstFraction = 0, worstCentroid = 0;
    // Random normals, plus axis-aligned and face-diagonal ones (the formula's hard cases).
    const Vec3 special[] = {{1, 0, 0}, {0, -1, 0}, {0, 0, 1}, {1, 1, 0}, {0, 1, -1}, {1, 1, 1}};
    for (int t = 0; t < 160; ++t) {
        Vec3 n = t < 24 ? normalize(special[t % 6]) : randomNormal(rng);
        const SplitVoxel voxel = voxelFor(n, unit(rng) * kSplitOffsetRange);
        // The reference uses the decoded plane so both sides see the same quantised geometry.
        n = decodePlaneNormal(voxel.plane);
        const float d = decodePlaneOffset(voxel.plane);
        Reference ref;
        integrate(n, d, 0, 0, 0, 1, 8, ref);
        const SplitParts p = splitParts(voxel);
        worstFraction = std::max(worstFraction, std::fabs(p.frontFraction - ref.front));
        for (int k = 0; k < 3; ++k) {
            if (ref.front > 1e-2)
                worstCentroid = std::max(worstCentroid,
                                         std::fabs(p.frontCentroid[k] - ref.frontX[k] / ref.front));
            if (ref.front < 1 - 1e-2)
                worstCentroid = std::max(
                    worstCentroid, std::fabs(p.backCentroid[k] - ref.backX[k] / (1 - ref.front)));
        }
    }
    EXPECT_LT(worstFraction, 1e-4);
    EXPECT_LT(worstCentroid, 1e-4);
    std::printf("splitParts vs reference: worst fraction error %.2e, worst centroid error %.2e\n",
                worstFraction, worstCentroid);
}

// The parts' volumes must balance: f cF + (1 - f) cB = 0 (the cube's centroid).
TEST(SplitParts, PartsBalanceAtTheCentre) {
    std::mt19937 rng(12);
    std::uniform_real_distribution<float> unit(-1.f, 1.f);
    for (int t = 0; t < 2000; ++t) {
        const SplitParts p = splitParts(voxelFor(randomNormal(rng), unit(rng) * kSplitOffsetRange));
        const Vec3 m = p.frontCentroid * p.frontFraction + p.backCentroid * (1 - p.frontFraction);
        EXPECT_LT(length(m), 2e-5f);
        EXPECT_GE(p.frontFraction, 0.f);
        EXPECT_LE(p.frontFraction, 1.f);
    }
}

TEST(SplitParts, OppositePlaneSwapsTheParts) {
    std::mt19937 rng(13);
    std::uniform_real_distribution<float> unit(-1.f, 1.f);
    for (int t = 0; t < 2000; ++t) {
        const Vec3 n = randomNormal(rng);
        const float d = unit(rng) * kSplitOffsetRange;
        // Quantise first so that (n, d) and (-n, -d) are exactly opposite planes.
        const SplitVoxel a = voxelFor(n, d);
        const Vec3 qn = decodePlaneNormal(a.plane);
        const float qd = decodePlaneOffset(a.plane);
        const SplitParts pa = splitParts(a);
        SplitVoxel b = a;
        b.plane = encodePlane(-qn, -qd);
        const SplitParts pb = splitParts(b);
        // Re-encoding the negated plane moves it by the codec's rounding, hence 2e-3; the
        // centroid of a sliver moves more, so centroids are compared for parts above 5 %.
        EXPECT_NEAR(pa.frontFraction, 1 - pb.frontFraction, 2e-3f);
        if (pa.frontFraction > 0.05f && pa.frontFraction < 0.95f) {
            EXPECT_LT(length(pa.frontCentroid - pb.backCentroid), 5e-3f);
            EXPECT_LT(length(pa.backCentroid - pb.frontCentroid), 5e-3f);
        }
    }
}

TEST(SplitParts, FractionFallsAsTheOffsetGrows) {
    std::mt19937 rng(14);
    for (int t = 0; t < 200; ++t) {
        const Vec3 n = randomNormal(rng);
        float previous = 2.f;
        for (int step = 0; step <= 200; ++step) {
            const float d = (float(step) / 100.f - 1.f) * kSplitOffsetRange;
            const float f = splitParts(voxelFor(n, d)).frontFraction;
            EXPECT_LE(f, previous + 1e-6f);
            previous = f;
        }
        EXPECT_GT(splitParts(voxelFor(n, -kSplitOffsetRange)).frontFraction, 0.999f);
        EXPECT_LT(splitParts(voxelFor(n, kSplitOffsetRange)).frontFraction, 0.001f);
    }
}

// Centroids lie in the cube and on the right side of the plane.
TEST(SplitParts, CentroidsOnTheirSides) {
    std::mt19937 rng(15);
    std::uniform_real_distribution<float> unit(-1.f, 1.f);
    for (int t = 0; t < 2000; ++t) {
        const SplitVoxel v = voxelFor(randomNormal(rng), unit(rng) * 0.8f * kSplitOffsetRange);
        const Vec3 n = decodePlaneNormal(v.plane);
        const float d = decodePlaneOffset(v.plane);
        const SplitParts p = splitParts(v);
        EXPECT_LE(maxComponent(vabs(p.frontCentroid)), 0.5f);
        EXPECT_LE(maxComponent(vabs(p.backCentroid)), 0.5f);
        if (p.frontFraction > 1e-3f) {
            EXPECT_GT(dot(n, p.frontCentroid), d - 1e-4f);
        }
        if (p.frontFraction < 1 - 1e-3f) {
            EXPECT_LT(dot(n, p.backCentroid), d + 1e-4f);
        }
    }
}

// The fit's ramp slope: the closed-form central section area against the derivative of the
// exact cut's volume (central difference, error ~1e-6 away from the kinks of the profile),
// on random, axis, face-diagonal and near-axis normals.
TEST(SplitParts, CentralSectionAreaIsTheSlopeOfTheCut) {
    std::mt19937 rng(12);
    EXPECT_NEAR(centralSectionArea(Vec3(1, 0, 0)), 1.f, 1e-6f);
    EXPECT_NEAR(centralSectionArea(Vec3(0, 1, 1)), std::sqrt(2.f), 1e-6f);
    EXPECT_NEAR(centralSectionArea(Vec3(1, 1, 1)), 3.f * std::sqrt(3.f) / 4.f, 1e-6f);
    const Vec3 special[] = {{1, 1e-3f, 0}, {1, 1, 1e-4f}, {1e-3f, 2e-3f, 1}, {0.3f, 0.3f, 1}};
    double worst = 0;
    for (int t = 0; t < 400; ++t) {
        const Vec3 n = t < 4 ? normalize(special[t]) : randomNormal(rng);
        const float h = 1e-3f;
        const double slope = (cutUnitCube(n, -h).frontVolume - cutUnitCube(n, h).frontVolume) /
                             (2.0 * double(h));
        worst = std::max(worst, std::fabs(double(centralSectionArea(n)) - slope) / slope);
    }
    EXPECT_LT(worst, 2e-3);
}

} // namespace
} // namespace svr
