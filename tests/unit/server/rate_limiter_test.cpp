// The per-address token bucket on its own clock: bursts, refill, separate addresses, no limit.
#include "net/rate_limiter.h"

#include <gtest/gtest.h>

namespace svr::net {
namespace {

using namespace std::chrono_literals;

TEST(RateLimiter, ABurstThenOnePerIntervalAndTheWaitToTheNextToken) {
    RateLimiter limiter(4, 8); // 4 per second, bursts of 8
    const auto t0 = RateLimiter::Clock::time_point{} + 1h;
    for (int i = 0; i < 8; ++i) EXPECT_EQ(limiter.take("a", t0), 0) << i;
    EXPECT_EQ(limiter.take("a", t0), 1); // empty: a token comes back in 0.25 s, said as 1 s
    EXPECT_EQ(limiter.take("a", t0 + 200ms), 1);
    EXPECT_EQ(limiter.take("a", t0 + 260ms), 0);
    EXPECT_EQ(limiter.take("a", t0 + 260ms), 1);
    // A long pause refills up to the burst, not beyond.
    for (int i = 0; i < 8; ++i) EXPECT_EQ(limiter.take("a", t0 + 1h), 0) << i;
    EXPECT_NE(limiter.take("a", t0 + 1h), 0);
}

TEST(RateLimiter, AddressesHaveTheirOwnBuckets) {
    RateLimiter limiter(1, 1);
    const auto t0 = RateLimiter::Clock::time_point{} + 1h;
    EXPECT_EQ(limiter.take("10.0.0.1", t0), 0);
    EXPECT_NE(limiter.take("10.0.0.1", t0), 0);
    EXPECT_EQ(limiter.take("10.0.0.2", t0), 0);
}

TEST(RateLimiter, SlowRatesWaitLonger) {
    RateLimiter limiter(0.25, 1); // a token every 4 s
    const auto t0 = RateLimiter::Clock::time_point{} + 1h;
    EXPECT_EQ(limiter.take("a", t0), 0);
    EXPECT_EQ(limiter.take("a", t0), 4);
}

TEST(RateLimiter, RateZeroIsNoLimit) {
    RateLimiter limiter(0, 0);
    EXPECT_FALSE(limiter.enabled());
    for (int i = 0; i < 1000; ++i) ASSERT_EQ(limiter.take("a"), 0);
}

TEST(RateLimiter, AFloodOfAddressesKeepsTheTableBounded) {
    RateLimiter limiter(1, 1);
    const auto t0 = RateLimiter::Clock::time_point{} + 1h;
    for (int i = 0; i < 70000; ++i) limiter.take("c" + std::to_string(i), t0);
    // Still answering, and a new address gets its burst.
    EXPECT_EQ(limiter.take("new", t0), 0);
}

} // namespace
} // namespace svr::net
