#include "loadtest/capacity.h"

namespace svr::loadtest {

using nlohmann::json;

json sweepCapacity(const std::vector<json>& runs, double fps, double p99Ms) {
    int sessions = 0;
    bool allPassed = !runs.empty();
    for (const json& run : runs) {
        const json& o = run["overall"];
        const bool held = o["fpsInteractiveMin"].get<double>() >= fps &&
                          o["latencyMs"]["p99"].get<double>() <= p99Ms &&
                          o["errors"]["count"].get<int>() == 0;
        if (!held) {
            allPassed = false;
            break;
        }
        sessions = o["sessions"].get<int>();
    }
    return {{"sessions", sessions}, {"fps", fps}, {"p99Ms", p99Ms}, {"atLimit", allPassed}};
}

} // namespace svr::loadtest
