// Nearest-rank percentiles: always a measured sample, p100 the maximum, order of input
// irrelevant, empty samples all zero.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "client/core/latency_stats.h"

namespace svr::client {
namespace {

TEST(LatencyStats, NearestRankOfOneToHundred) {
    std::vector<double> v;
    for (int i = 100; i >= 1; --i)
        v.push_back(i);
    std::shuffle(v.begin(), v.end(), std::mt19937(3));
    const SampleSummary s = summarize(v);
    EXPECT_EQ(s.count, 100u);
    EXPECT_DOUBLE_EQ(s.p50, 50);
    EXPECT_DOUBLE_EQ(s.p95, 95);
    EXPECT_DOUBLE_EQ(s.p99, 99);
    EXPECT_DOUBLE_EQ(s.max, 100);
    EXPECT_DOUBLE_EQ(s.min, 1);
    EXPECT_DOUBLE_EQ(s.mean, 50.5);
    EXPECT_DOUBLE_EQ(percentile(v, 0), 1);
    EXPECT_DOUBLE_EQ(percentile(v, 100), 100);
    EXPECT_DOUBLE_EQ(percentile(v, 0.5), 1);
    EXPECT_DOUBLE_EQ(percentile(v, 50.5), 51);
}

TEST(LatencyStats, SmallSamples) {
    EXPECT_DOUBLE_EQ(percentile({7}, 99), 7);
    const SampleSummary s = summarize({10, 20, 30, 40});
    EXPECT_DOUBLE_EQ(s.p50, 20); // ceil(0.5 * 4) = 2nd
    EXPECT_DOUBLE_EQ(s.p95, 40);
    const SampleSummary none = summarize({});
    EXPECT_EQ(none.count, 0u);
    EXPECT_DOUBLE_EQ(none.p99, 0);
    const auto j = toJson(s);
    for (const char* key : {"count", "mean", "min", "p50", "p95", "p99", "max"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["count"].get<int>(), 4);
}

} // namespace
} // namespace svr::client
