#include "builder/downsample.h"
#include "builder/downsample_rows.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace svr {

TEST(Downsample, MedianOf8IsTheLowerMedianOfTheChildren) {
    std::mt19937 rng(8);
    for (int trial = 0; trial < 200000; ++trial) {
        std::uint16_t v[8];
        const std::uint32_t range = trial % 5 == 0 ? 3 : 65536; // many ties, or none
        for (auto& x : v) x = std::uint16_t(rng() % range);
        std::uint16_t sorted[8];
        std::copy(v, v + 8, sorted);
        std::sort(sorted, sorted + 8);
        ASSERT_EQ(medianOf8(v), sorted[3]);
    }
}

TEST(Downsample, MajorityAndAverage) {
    const std::uint16_t labels[8] = {5, 2, 5, 9, 2, 5, 1, 1};
    EXPECT_EQ(majorityOf8(labels), 5);
    const std::uint16_t tie[8] = {7, 7, 3, 3, 9, 9, 4, 4};
    EXPECT_EQ(majorityOf8(tie), 3); // ties go to the smallest label
    const std::uint16_t values[8] = {0, 0, 0, 0, 1, 1, 1, 1};
    EXPECT_EQ(averageOf8(values), 1); // 0.5 rounds up
}

} // namespace svr

namespace svr {

// The row versions the builder uses against the per-voxel definitions, on even and odd rows
// (the last parent of an odd row clamps its x) and on values with many ties and none.
TEST(Downsample, RowsMatchTheVoxelDefinitions) {
    std::mt19937 rng(81);
    for (std::int64_t width : {1, 2, 7, 16, 33, 64, 129}) {
        for (std::uint32_t range : {3u, 256u, 65536u}) {
            std::vector<std::uint16_t> data[8];
            for (auto& row : data) {
                row.resize(std::size_t(width));
                for (auto& v : row) v = std::uint16_t(rng() % range);
            }
            ChildRows nearestIn{{data[0].data(), data[1].data(), data[2].data(), data[3].data()}, width};
            ChildRows linearIn{{data[4].data(), data[5].data(), data[6].data(), data[7].data()}, width};
            const std::int64_t parents = (width + 1) / 2;
            const std::size_t count = std::size_t(parents);
            std::vector<std::uint16_t> median(count), majority(count), average(count), average2(count);
            medianAndAverageRow(nearestIn, linearIn, median.data(), average.data());
            majorityAndAverageRow(nearestIn, linearIn, majority.data(), average2.data());
            for (std::int64_t x2 = 0; x2 < parents; ++x2) {
                const std::int64_t x0 = 2 * x2, x1 = std::min(2 * x2 + 1, width - 1);
                std::uint16_t n[8], l[8];
                for (int r = 0; r < 4; ++r) {
                    n[2 * r] = data[r][std::size_t(x0)];
                    n[2 * r + 1] = data[r][std::size_t(x1)];
                    l[2 * r] = data[4 + r][std::size_t(x0)];
                    l[2 * r + 1] = data[4 + r][std::size_t(x1)];
                }
                const std::size_t i = std::size_t(x2);
                ASSERT_EQ(median[i], medianOf8(n)) << "width " << width << " parent " << x2;
                ASSERT_EQ(majority[i], majorityOf8(n)) << "width " << width << " parent " << x2;
                ASSERT_EQ(average[i], averageOf8(l)) << "width " << width << " parent " << x2;
                ASSERT_EQ(average2[i], averageOf8(l));
            }
        }
    }
}

} // namespace svr
