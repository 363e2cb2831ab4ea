// The load test's report: per session and overall figures from the records (results.h), as
// REPORT.json and a printed table. Definitions (also in --help and docs/ARCHITECTURE.md):
//  - interactive fps: interactive frames of a burst that arrive during it (from its first to
//    its last input), over the bursts' total length;
//  - fps: every frame after the warm-up over the session's replay time;
//  - latency: of interactive frames, arrival minus the send time of the input each answers;
//  - input latency: of every input, superseded ones too: until the first frame that shows it
//    or a newer input (what a user moving the mouse waits);
//  - time to final: a burst's last input to the arrival of the final frame answering it;
//  - rest: latency minus the server's queue + render + encode times (the wait for the frame
//    in flight, the write queue, the network, the client);
//  - superseded: inputs no frame answered (newest wins), not errors; dropped: gaps in the frame
//    numbers (a frame the server replaced before sending it).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "loadtest/http_mode.h"
#include "loadtest/options.h"
#include "loadtest/results.h"

namespace svr::loadtest {

// {"config", "overall", "sessions": [...], "profile"} of one stream run.
nlohmann::json streamReport(const Options& options, const nlohmann::json& config,
                            const std::vector<SessionResult>& sessions, double runMs);
// {"config", "overall", "clients": [...]} of one --http run.
nlohmann::json httpReport(const Options& options, const nlohmann::json& config,
                          const std::vector<HttpClientResult>& clients, double runMs);

// The tables printed after a run (stdout).
void printStreamTable(const nlohmann::json& report);
void printHttpTable(const nlohmann::json& report);
void printSweepTable(const nlohmann::json& sweep);

// Writes JSON atomically (a temporary file renamed); svr::Error naming the file.
void writeJson(const std::string& path, const nlohmann::json& j);

} // namespace svr::loadtest
