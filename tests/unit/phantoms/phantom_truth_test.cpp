#include "phantoms/phantom.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace svr {

namespace {

struct Voxel {
    float centre; // truth at the centre
    float lo, hi; // range of the truth over the voxel (corners and centre)
    bool uniform() const { return lo == hi; }
};

Voxel sample(const Phantom& p, std::int64_t x, std::int64_t y, std::int64_t z) {
    Vec3 c{float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f};
    Voxel v{p.truthAt(c), p.truthAt(c), p.truthAt(c)};
    // The truth over the 3x3x3 block of voxel centres around it: a voxel is "uniform" only when
    // no surface comes within a voxel of it (the partial-volume ramp of an oblique or strongly
    // curved surface reaches a little beyond the voxel's own cube).
    for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx) {
                float t = p.truthAt({c.x + float(dx), c.y + float(dy), c.z + float(dz)});
                v.lo = std::min(v.lo, t);
                v.hi = std::max(v.hi, t);
            }
    return v;
}

std::vector<std::uint16_t> readAll(Phantom& p) {
    std::vector<std::uint16_t> all(std::size_t(p.info().voxelCount()));
    p.readSlices(0, p.info().dims[2], all.data());
    return all;
}

} // namespace

TEST(PhantomTruth, CtVoxelsAreTruthPlusNoise) {
    PhantomPtr ct = createPhantom("ct", {80, 72, 64}, 3);
    const auto& d = ct->info().dims;
    auto voxels = readAll(*ct);
    const float tolerance = ct->noiseAmplitude() + 0.5f;
    std::int64_t uniform = 0, boundary = 0, partial = 0;
    for (std::int64_t z = 0; z < d[2]; ++z)
        for (std::int64_t y = 0; y < d[1]; ++y)
            for (std::int64_t x = 0; x < d[0]; ++x) {
                float value = voxels[std::size_t((z * d[1] + y) * d[0] + x)];
                Voxel t = sample(*ct, x, y, z);
                if (t.uniform()) {
                    ++uniform;
                    ASSERT_LE(std::fabs(value - t.centre), tolerance) << x << "," << y << "," << z;
                } else {
                    ++boundary;
                    // Partial volume: between the materials that meet here, give or take noise.
                    ASSERT_GE(value, t.lo - tolerance) << x << "," << y << "," << z;
                    ASSERT_LE(value, t.hi + tolerance) << x << "," << y << "," << z;
                    partial += value > t.lo + tolerance && value < t.hi - tolerance;
                }
            }
    EXPECT_GT(uniform, boundary * 2); // a small grid: many voxels are near some surface
    EXPECT_GT(partial, boundary / 10) << "interfaces must show partial-volume values";
}

TEST(PhantomTruth, CtHasItsMaterials) {
    PhantomPtr ct = createPhantom("ct", {64, 64, 64});
    Vec3 centre{32, 32, 32};
    EXPECT_EQ(ct->truthAt({0.5f, 0.5f, 0.5f}), 0.f); // air in the corner
    EXPECT_GT(ct->truthAt(centre), 60.f);            // brain
    EXPECT_LT(ct->truthAt(centre), 80.f);
    // Walking out from the centre along x crosses brain, bone, tissue, air in that order.
    std::vector<float> seen;
    for (float x = 32; x < 64; x += 0.25f) {
        float t = ct->truthAt({x, 32, 34});
        if (seen.empty() || seen.back() != t) seen.push_back(t);
    }
    ASSERT_GE(seen.size(), 4u);
    EXPECT_EQ(seen[seen.size() - 3], 140.f); // skull
    EXPECT_EQ(seen.back(), 0.f);
}

TEST(PhantomTruth, SceneVoxelsAreTheirCentres) {
    for (const char* name : {"labels", "sheets", "shells"}) {
        PhantomPtr p = createPhantom(name, {57, 61, 53});
        const auto& d = p->info().dims;
        auto voxels = readAll(*p);
        std::int64_t mismatches = 0, nonzero = 0;
        for (std::int64_t z = 0; z < d[2]; ++z)
            for (std::int64_t y = 0; y < d[1]; ++y)
                for (std::int64_t x = 0; x < d[0]; ++x) {
                    std::uint16_t value = voxels[std::size_t((z * d[1] + y) * d[0] + x)];
                    Vec3 c{float(x) + 0.5f, float(y) + 0.5f, float(z) + 0.5f};
                    nonzero += value != 0;
                    mismatches += float(value) != p->truthAt(c);
                }
        EXPECT_GT(nonzero, 100) << name;
        // Voxels are point samples of the scene at their centres; only centres within rounding
        // of a surface may come out on the other side.
        EXPECT_LE(mismatches, 3) << name;
    }
}

TEST(PhantomTruth, AxisAlignedSheetsAreOneVoxelThick) {
    PhantomPtr sheets = createPhantom("sheets", {64, 64, 64});
    auto voxels = readAll(*sheets);
    // The first sheet (value 250) is normal to x: along every x line through it, one voxel.
    int lines = 0, single = 0;
    for (int z = 20; z < 44; ++z)
        for (int y = 20; y < 44; ++y) {
            int count = 0;
            for (int x = 0; x < 64; ++x)
                count += voxels[std::size_t((z * 64 + y) * 64 + x)] == 250;
            EXPECT_LE(count, 1);
            ++lines;
            single += count == 1;
        }
    EXPECT_GT(single, lines * 9 / 10); // others cross it in places
}

TEST(PhantomTruth, ObliqueSheetsAreOneVoxelAlongTheirMainAxis) {
    PhantomPtr sheets = createPhantom("sheets", {64, 64, 64});
    auto voxels = readAll(*sheets);
    // The sheet of value 150 has normal (1,2,3): one voxel on each z line through its middle.
    int lines = 0, single = 0;
    for (int y = 22; y < 30; ++y)
        for (int x = 34; x < 42; ++x) {
            int count = 0;
            for (int z = 0; z < 64; ++z)
                count += voxels[std::size_t((z * 64 + y) * 64 + x)] == 150;
            EXPECT_LE(count, 1) << x << "," << y;
            ++lines;
            single += count == 1;
        }
    EXPECT_GT(single, lines * 8 / 10);
}

} // namespace svr
