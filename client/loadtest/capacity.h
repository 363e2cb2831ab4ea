// A sweep's capacity: the largest session count that, with every count below it, held the bar:
// each session's interactive frames/s at least `fps` (overall.fpsInteractiveMin), the latency's
// p99 at most `p99Ms`, no errors. `runs` are the sweep's stream reports in increasing session
// counts. {"sessions": N (0 when the first count failed), "fps", "p99Ms", "atLimit": the
// sweep's last count passed (the capacity is at least N: sweep further)}.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

namespace svr::loadtest {

nlohmann::json sweepCapacity(const std::vector<nlohmann::json>& runs, double fps, double p99Ms);

} // namespace svr::loadtest
