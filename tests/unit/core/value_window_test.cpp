// The display window from a histogram: Otsu's threshold between background and foreground, up
// to the foreground's 99.5th percentile, in real units; unknown where there is nothing to split.
#include "volume/value_window.h"

#include <gtest/gtest.h>

namespace svr {
namespace {

// 256 bins over stored 0..255 (one value per bin): a background peak at 10 and a foreground
// spread evenly over bins 100..199.
std::vector<std::uint64_t> backgroundAndTissue(std::uint64_t background, std::uint64_t perBin) {
    std::vector<std::uint64_t> h(256, 0);
    h[10] = background;
    for (int b = 100; b < 200; ++b) h[std::size_t(b)] = perBin;
    return h;
}

TEST(ValueWindow, StartsBetweenBackgroundAndForegroundAndEndsAtTheirTopPercentile) {
    ValueMapping identity;
    for (std::uint64_t background : {1000ull, 100000ull}) { // a small or an overwhelming background
        ValueWindow w = foregroundWindow(backgroundAndTissue(background, 100), 0, 255, identity);
        ASSERT_TRUE(w.known());
        EXPECT_GT(w.lo, 10.0) << background;   // above the background peak
        EXPECT_LE(w.lo, 100.0) << background;  // at or below the first tissue bin
        // 99.5 % of 10,000 foreground voxels: bin 199 (the 9,950th voxel), whose end is 200.
        EXPECT_DOUBLE_EQ(w.hi, 200.0) << background;
    }
}

TEST(ValueWindow, IsInRealUnitsAndOrderedForANegativeSlope) {
    ValueMapping m;
    m.slope = -2.0;
    m.intercept = 1000.0;
    ValueWindow w = foregroundWindow(backgroundAndTissue(1000, 100), 0, 255, m);
    ASSERT_TRUE(w.known());
    EXPECT_DOUBLE_EQ(w.lo, 1000.0 - 2.0 * 200.0);
    EXPECT_LT(w.hi, 1000.0 - 2.0 * 10.0);
}

TEST(ValueWindow, BinsWiderThanOneValueMapToTheirStoredRange) {
    // 256 bins over stored 0..65535: each bin 256 values wide.
    ValueWindow w = foregroundWindow(backgroundAndTissue(1000, 100), 0, 65535, ValueMapping{});
    ASSERT_TRUE(w.known());
    EXPECT_DOUBLE_EQ(w.hi, 200.0 * 256.0);
    EXPECT_LE(w.lo, 100.0 * 256.0);
    EXPECT_GT(w.lo, 10.0 * 256.0);
}

TEST(ValueWindow, UnknownWithoutTwoOccupiedBins) {
    std::vector<std::uint64_t> one(256, 0);
    one[40] = 500;
    EXPECT_FALSE(foregroundWindow(one, 0, 255, ValueMapping{}).known());
    EXPECT_FALSE(foregroundWindow(std::vector<std::uint64_t>(256, 0), 0, 255, ValueMapping{}).known());
    EXPECT_FALSE(foregroundWindow({}, 0, 255, ValueMapping{}).known());
    EXPECT_FALSE(foregroundWindow(backgroundAndTissue(10, 10), 7, 7, ValueMapping{}).known());
}

} // namespace
} // namespace svr
