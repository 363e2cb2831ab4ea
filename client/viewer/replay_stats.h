// What a headless replay saw, and the summary it writes to DIR/stats.json and prints:
// frames by kind, fps, input-to-frame latency percentiles (interactive frames: now minus the
// echoed clientTime), time to final per still period (from its input to the final frame
// answering it; a period the next burst cut short has none), bytes per second, errors.
// Times are ms of the client clock from the replay's start (the first step), so the hello's
// frames have negative times.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace svr::client {

struct ReplayFrame {
    std::string file;      // under DIR, e.g. "frame-000012.jpg"
    nlohmann::json header; // the frame's JSON header as it came
    double receivedMs = 0; // from the replay's start
    double latencyMs = -1; // now - clientTime, -1 without one
    std::size_t bytes = 0; // the whole WebSocket message
};

struct ReplayInput {
    std::uint64_t seq = 0;
    int step = -1; // index in the path, -1 for the hello
    double sentMs = 0;
};

struct ReplayLog {
    std::string dataset, path;
    int width = 0, height = 0;
    std::size_t steps = 0;
    double pathMs = 0; // the path's duration
    double endMs = 0;  // when the replay stopped listening
    std::vector<ReplayFrame> frames;
    std::vector<ReplayInput> inputs; // the hello first, then each view step
    // The input each still period rests on: the last view before an interaction end, and the
    // path's last view. Empty: every final frame counts as ending one.
    std::vector<std::uint64_t> stillInputs;
    std::vector<std::string> errors; // the server's error messages, and our own failures
    std::vector<std::string> notices;
    std::size_t textBytes = 0;
    bool lastFinal = false; // a final frame answered the last input
    double lastTimeToFinalMs = -1;
};

nlohmann::json replayStats(const ReplayLog& log);
// The table printed after a replay.
std::string summaryTable(const nlohmann::json& stats);

} // namespace svr::client
