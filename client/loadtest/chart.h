// The report's charts, drawn into an RGBA image with the built-in font (image/text.h) and
// written as PNG: no plotting library.
//  - a run: interactive latency over time (a point per frame, one colour per session; final
//    frames' time to final as hollow squares) above a histogram of interactive latency with
//    its p50/p95/p99 marked;
//  - a sweep: interactive frames/s per session (mean and slowest session) and latency p50/p99
//    against the number of sessions.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "loadtest/results.h"

namespace svr::loadtest {

void writeRunChart(const std::string& path, int width, int height, const std::string& title,
                   const std::vector<SessionResult>& sessions);
// `runs`: the reports of the sweep's runs (streamReport), in increasing session count.
void writeSweepChart(const std::string& path, int width, int height, const std::string& title,
                     const std::vector<nlohmann::json>& runs);

} // namespace svr::loadtest
