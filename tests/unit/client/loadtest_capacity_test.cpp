// A sweep's capacity (client/loadtest/capacity.h) on made-up runs: the largest count that, with
// every count below it, held the bar; a count that passes after one that failed does not count.
#include <gtest/gtest.h>

#include "loadtest/capacity.h"

namespace svr::loadtest {
namespace {

using nlohmann::json;

json run(int sessions, double fpsMin, double p99, int errors = 0) {
    return {{"overall",
             {{"sessions", sessions},
              {"fpsInteractiveMin", fpsMin},
              {"latencyMs", {{"p99", p99}}},
              {"errors", {{"count", errors}}}}}};
}

TEST(LoadtestCapacity, TheLargestCountHeldWithEveryCountBelow) {
    // 32 misses the fps bar; 64 holds it again, but after a count that failed.
    const json c = sweepCapacity({run(8, 60, 10), run(16, 40, 20), run(32, 25, 30), run(64, 50, 10)}, 30, 33);
    EXPECT_EQ(c["sessions"], 16);
    EXPECT_FALSE(c["atLimit"].get<bool>());
    EXPECT_EQ(c["fps"], 30.0);
    EXPECT_EQ(c["p99Ms"], 33.0);
}

TEST(LoadtestCapacity, EachPartOfTheBarCounts) {
    EXPECT_EQ(sweepCapacity({run(2, 60, 10), run(4, 60, 34)}, 30, 33)["sessions"], 2) << "p99 above";
    EXPECT_EQ(sweepCapacity({run(2, 60, 10), run(4, 60, 10, 1)}, 30, 33)["sessions"], 2) << "an error";
    EXPECT_EQ(sweepCapacity({run(2, 60, 10), run(4, 29.9, 10)}, 30, 33)["sessions"], 2) << "fps below";
    EXPECT_EQ(sweepCapacity({run(2, 30, 33)}, 30, 33)["sessions"], 2) << "the bar itself holds";
}

TEST(LoadtestCapacity, AtTheSweepsTopAndBelowItsFirst) {
    const json top = sweepCapacity({run(1, 60, 10), run(2, 60, 12)}, 30, 33);
    EXPECT_EQ(top["sessions"], 2);
    EXPECT_TRUE(top["atLimit"].get<bool>());
    const json none = sweepCapacity({run(1, 20, 10), run(2, 60, 12)}, 30, 33);
    EXPECT_EQ(none["sessions"], 0);
    EXPECT_FALSE(none["atLimit"].get<bool>());
    const json empty = sweepCapacity({}, 30, 33);
    EXPECT_EQ(empty["sessions"], 0);
    EXPECT_FALSE(empty["atLimit"].get<bool>());
}

} // namespace
} // namespace svr::loadtest
