// The headless replay's summary: frames by kind, latency percentiles over interactive frames,
// time to final per still period, the server's skipped frame numbers, rates.
#include <gtest/gtest.h>

#include "client/viewer/replay_stats.h"

namespace svr::client {
namespace {

ReplayFrame make(int seq, int input, const char* kind, double at, double latency) {
    ReplayFrame f;
    f.file = "frame-" + std::to_string(seq) + ".jpg";
    f.header = {
        {"seq", seq}, {"input", input}, {"kind", kind}, {"final", std::string(kind) == "final"}};
    f.receivedMs = at;
    f.latencyMs = latency;
    f.bytes = 1000;
    return f;
}

TEST(ReplayStats, SummarisesFramesLatencyAndTimeToFinal) {
    ReplayLog log;
    log.dataset = "ct";
    log.path = "p.json";
    log.width = log.height = 64;
    log.steps = 3;
    log.pathMs = 500;
    log.inputs = {{1, -1, 0}, {2, 0, 0}, {3, 1, 100}};
    log.frames = {make(1, 2, "interactive", 10, 10), make(2, 3, "interactive", 120, 20),
                  make(4, 3, "refine", 300, 200), make(5, 3, "final", 500, 400)};
    log.textBytes = 100;
    log.lastFinal = true;
    log.lastTimeToFinalMs = 400;
    const nlohmann::json s = replayStats(log);
    EXPECT_EQ(s["frames"]["total"], 4);
    EXPECT_EQ(s["frames"]["interactive"], 2);
    EXPECT_EQ(s["frames"]["final"], 1);
    EXPECT_EQ(s["frames"]["droppedByServer"], 1); // frame 3 never came
    EXPECT_EQ(s["latencyMs"]["count"], 2);
    EXPECT_EQ(s["latencyMs"]["p50"], 10);
    EXPECT_EQ(s["latencyMs"]["p99"], 20);
    ASSERT_EQ(s["stillPeriods"].size(), 1u); // without stillInputs: one per final frame
    EXPECT_EQ(s["stillPeriods"][0]["step"], 1);
    EXPECT_EQ(s["stillPeriods"][0]["timeToFinalMs"], 400);
    EXPECT_EQ(s["stillPeriodsFinal"], 1);
    EXPECT_EQ(s["bytes"], 4100);
    EXPECT_DOUBLE_EQ(s["fps"].get<double>(), 4 / 0.5);
    EXPECT_EQ(s["lastTimeToFinalMs"], 400);
    const std::string table = summaryTable(s);
    EXPECT_NE(table.find("interactive 2, refine 1, final 1"), std::string::npos) << table;
    EXPECT_NE(table.find("after the last input 400.0 ms"), std::string::npos) << table;
}

TEST(ReplayStats, AStillPeriodCutShortHasNoFinal) {
    ReplayLog log;
    log.inputs = {{1, -1, 0}, {2, 0, 0}, {3, 2, 100}};
    log.stillInputs = {2, 3}; // the first burst's rest was cut short by the second burst
    log.frames = {make(1, 2, "interactive", 10, 10), make(2, 2, "refine", 60, 60),
                  make(3, 3, "interactive", 120, 20), make(4, 3, "final", 500, 400)};
    const nlohmann::json s = replayStats(log);
    ASSERT_EQ(s["stillPeriods"].size(), 2u);
    EXPECT_EQ(s["stillPeriods"][0]["final"], false);
    EXPECT_FALSE(s["stillPeriods"][0].contains("timeToFinalMs"));
    EXPECT_EQ(s["stillPeriods"][1]["final"], true);
    EXPECT_EQ(s["stillPeriods"][1]["step"], 2);
    EXPECT_EQ(s["stillPeriodsFinal"], 1);
    EXPECT_EQ(s["timeToFinalMs"]["count"], 1);
    EXPECT_NE(summaryTable(s).find("1 of 2 still periods reached a final frame"), std::string::npos);
}

TEST(ReplayStats, AnEmptyReplayHasZeros) {
    ReplayLog log;
    log.errors = {"cannot connect"};
    const nlohmann::json s = replayStats(log);
    EXPECT_EQ(s["frames"]["total"], 0);
    EXPECT_EQ(s["latencyMs"]["p50"], 0);
    EXPECT_EQ(s["errors"]["count"], 1);
    EXPECT_FALSE(summaryTable(s).empty());
}

} // namespace
} // namespace svr::client
