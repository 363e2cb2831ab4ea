// Macro cells and the host fast paths of the core's arithmetic: cell ranges cover exactly the
// voxels a ray through the cell can read (the margin included), occupancy follows the transfer
// function, and floorToInt / ceilToInt / absorbed / specularPower match the libm functions they
// stand in for.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/macro_cells.h"
#include "render/shading.h"
#include "render/specular_table.h"
#include "render/transfer_function.h"

namespace svr {
namespace {

Brick valueBrick(int edge, int apron) {
    Brick b;
    b.edge = edge;
    b.apron = apron;
    b.values.assign(b.voxelCount(), 10);
    return b;
}

std::size_t at(const Brick& b, int i, int j, int k) {
    const int s = b.stride();
    return (std::size_t(k + b.apron) * s + std::size_t(j + b.apron)) * s + std::size_t(i + b.apron);
}

std::uint16_t cellMax(const std::vector<std::uint32_t>& r, int cells, int ci, int cj, int ck) {
    return std::uint16_t(r[(std::size_t(ck) * cells + std::size_t(cj)) * cells + std::size_t(ci)] >> 16);
}

TEST(MacroCells, RangesCoverTheCellAndItsMargin) {
    const int k = kMacroCell;
    Brick b = valueBrick(2 * k, 1); // 2 x 2 x 2 cells
    b.values[at(b, k, 0, 0)] = 200; // the first voxel of cell (1, 0, 0)
    for (int margin : {0, 1}) {
        auto r = macroCellRanges(b, margin);
        ASSERT_EQ(r.size(), 8u);
        EXPECT_EQ(cellMax(r, 2, 1, 0, 0), 200);
        // Cell (0, 0, 0) reads that voxel only through its margin.
        EXPECT_EQ(cellMax(r, 2, 0, 0, 0), margin ? 200 : 10) << "margin " << margin;
        EXPECT_EQ(cellMax(r, 2, 0, 1, 0), 10);
        EXPECT_EQ(std::uint16_t(r[1] & 0xffff), 10);
    }
    b.values[at(b, -1, 0, 0)] = 300; // in the apron: only the margin of cell (0, 0, 0) sees it
    EXPECT_EQ(cellMax(macroCellRanges(b, 1), 2, 0, 0, 0), 300);
    EXPECT_EQ(cellMax(macroCellRanges(b, 0), 2, 0, 0, 0), 10);
    // The margin reaches one voxel and no further.
    Brick c = valueBrick(2 * k, 1);
    c.values[at(c, k + 1, 0, 0)] = 400;
    EXPECT_EQ(cellMax(macroCellRanges(c, 1), 2, 0, 0, 0), 10);
    EXPECT_EQ(cellMax(macroCellRanges(c, 1), 2, 1, 0, 0), 400);
}

TEST(MacroCells, SplitRangesHoldBothSides) {
    Brick b;
    const int e = 2 * kMacroCell - 1; // not a multiple of the cell: the last cell is partial
    b.edge = e;
    b.split.assign(b.voxelCount(), makeUniformVoxel(5));
    b.split[std::size_t(((e - 1) * e + e - 1) * e + e - 1)] = makeSplitVoxel(3, 900, Vec3(0, 0, 1), 0.f);
    auto r = macroCellRanges(b, 0);
    ASSERT_EQ(r.size(), 8u);
    EXPECT_EQ(r[7], 3u | (900u << 16)); // both sides below and above the others
    EXPECT_EQ(r[0], 5u | (5u << 16));
    Brick uniform;
    uniform.uniform = true;
    EXPECT_TRUE(macroCellRanges(uniform, 0).empty());
}

TEST(MacroCells, OccupancyFollowsTheTransferFunction) {
    VolumeInfo info;
    info.dims = {4, 4, 4};
    info.storedBits = 8;
    TransferFunctionSpec spec;
    spec.colors = {ColorPoint{0, 1, 1, 1}};
    spec.opacities = {OpacityPoint{0, 0}, OpacityPoint{100, 0}, OpacityPoint{101, 1}, OpacityPoint{255, 1}};
    TransferFunction tf(spec, info, 0, 255);
    std::vector<std::uint32_t> ranges = {0u | (100u << 16), 50u | (101u << 16), 200u | (200u << 16)};
    std::uint8_t out[3] = {9, 9, 9};
    markOccupied(ranges, tf, out);
    EXPECT_EQ(out[0], 0);
    EXPECT_EQ(out[1], 1);
    EXPECT_EQ(out[2], 1);
}

TEST(HostArithmetic, FloorAndCeilToIntMatchLibm) {
    for (float v : {-3.f, -2.5f, -1.f, -0.75f, -0.f, 0.f, 1e-7f, 0.5f, 1.f, 2.999f, 31.f, 1e6f + 0.5f,
                    -1e6f - 0.5f, std::nextafter(4.f, 0.f), std::nextafter(-4.f, 0.f)}) {
        EXPECT_EQ(floorToInt(v), int(std::floor(v))) << v;
        EXPECT_EQ(ceilToInt(v), int(std::ceil(v))) << v;
    }
}

TEST(HostArithmetic, AbsorbedMatchesExpm1) {
    for (double x = 0.0; x < 40.0; x = x * 1.07 + 1e-6) {
        const double want = -std::expm1(-x);
        EXPECT_NEAR(absorbed(float(x)), want, 2e-7 * want + 1e-12) << x;
    }
}

TEST(HostArithmetic, IntegerSpecularPowerMatchesPowf) {
    for (float shininess : {0.f, 1.f, 7.f, 32.f, 100.f, 12.5f})
        for (float nl : {0.f, 0.1f, 0.5f, 0.9f, 0.999f, 1.f})
            EXPECT_NEAR(specularPower(nl, shininess), std::pow(nl, shininess),
                        1e-6f * std::pow(nl, shininess) + 1e-30f)
                << nl << "^" << shininess;
}

TEST(HostArithmetic, SpecularTableMatchesThePower) {
    std::vector<float> table;
    for (float shininess : {2.f, 7.f, 32.f, 100.f, 12.5f, 1000.f}) {
        Lighting l;
        l.shininess = shininess;
        fillSpecularTable(l, table);
        ASSERT_GE(table.size(), 2u) << shininess;
        const SpecularTable t{table.data(), int(table.size())};
        for (double nl = 0.0; nl <= 1.0; nl += 1.0 / 4099.0) {
            const float want = l.specular * float(std::pow(nl, double(shininess)));
            // 2e-5 of interpolation, and the float table's own rounding
            EXPECT_NEAR(lightTermsFor(float(nl), l, t).spec, want, 2e-5f + 1e-6f) << nl << "^" << shininess;
        }
        EXPECT_NEAR(lightTermsFor(1.f, l, t).spec, l.specular, 1e-6f);
        EXPECT_EQ(lightTermsFor(0.f, l, t).spec, 0.f);
        // n.l a rounding past 1, infinite (a normal whose length underflowed) or NaN: the
        // table's ends, never past them.
        EXPECT_NEAR(lightTermsFor(1.0000001f, l, t).spec, l.specular, 1e-6f);
        EXPECT_NEAR(lightTermsFor(std::numeric_limits<float>::infinity(), l, t).spec, l.specular, 1e-6f);
        EXPECT_EQ(lightTermsFor(std::numeric_limits<float>::quiet_NaN(), l, t).spec, 0.f);
    }
    Lighting rough; // below 2 the power's curvature is unbounded near 0: no table
    rough.shininess = 1.5f;
    fillSpecularTable(rough, table);
    EXPECT_TRUE(table.empty());
}

} // namespace
} // namespace svr
