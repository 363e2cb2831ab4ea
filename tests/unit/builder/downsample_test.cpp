#include "builder/downsample.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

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
