#include "client/viewer/replay_stats.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "client/core/latency_stats.h"

namespace svr::client {

using nlohmann::json;

json replayStats(const ReplayLog& log) {
    std::map<std::string, int> byKind{{"interactive", 0}, {"refine", 0}, {"final", 0}};
    std::vector<double> interactiveLatency, allLatency;
    std::map<std::uint64_t, const ReplayInput*> inputs;
    for (const ReplayInput& i : log.inputs)
        inputs[i.seq] = &i;
    json stillPeriods = json::array();
    std::vector<double> timesToFinal;
    std::map<std::uint64_t, const ReplayFrame*> finals; // input -> the final frame answering it
    std::size_t bytes = log.textBytes;
    std::int64_t lastSeq = -1, serverDropped = 0;
    double firstMs = 0, lastMs = 0;
    for (const ReplayFrame& f : log.frames) {
        const std::string kind = f.header.value("kind", std::string("?"));
        ++byKind[kind];
        bytes += f.bytes;
        if (f.latencyMs >= 0) {
            allLatency.push_back(f.latencyMs);
            if (kind == "interactive") interactiveLatency.push_back(f.latencyMs);
        }
        // Frame numbers the server skipped: frames it replaced before sending (newest wins).
        const std::int64_t seq = f.header.value("seq", std::int64_t(-1));
        if (lastSeq >= 0 && seq > lastSeq + 1) serverDropped += seq - lastSeq - 1;
        lastSeq = std::max(lastSeq, seq);
        if (f.header.value("final", false))
            finals.emplace(f.header.value("input", std::uint64_t(0)), &f);
    }
    std::vector<std::uint64_t> still = log.stillInputs;
    if (still.empty())
        for (const auto& [input, frame] : finals)
            still.push_back(input);
    int reached = 0;
    for (const std::uint64_t input : still) {
        auto in = inputs.find(input);
        json period{{"input", input},
                    {"step", in == inputs.end() ? json(nullptr) : json(in->second->step)},
                    {"final", false}};
        auto fin = finals.find(input);
        if (fin != finals.end()) {
            const ReplayFrame& f = *fin->second;
            ++reached;
            period["final"] = true;
            period["frame"] = f.file;
            period["finalAtMs"] = f.receivedMs;
            if (f.latencyMs >= 0) {
                period["timeToFinalMs"] = f.latencyMs;
                timesToFinal.push_back(f.latencyMs);
            }
        }
        stillPeriods.push_back(period);
    }
    if (!log.frames.empty()) {
        firstMs = std::min(0.0, log.frames.front().receivedMs);
        lastMs = log.frames.back().receivedMs;
    }
    // Rates over the replay: from its start (or the hello's first frame) to the last frame.
    const double spanS = std::max(1e-3, (lastMs - firstMs) / 1000.0);
    json stats{
        {"dataset", log.dataset},
        {"path", log.path},
        {"size", {log.width, log.height}},
        {"steps", log.steps},
        {"inputs", log.inputs.size()},
        {"pathMs", log.pathMs},
        {"durationMs", lastMs - firstMs},
        {"frames",
         {{"total", log.frames.size()},
          {"interactive", byKind["interactive"]},
          {"refine", byKind["refine"]},
          {"final", byKind["final"]},
          {"droppedByServer", serverDropped}}},
        {"fps", double(log.frames.size()) / spanS},
        {"latencyMs",
         toJson(summarize(interactiveLatency.empty() ? allLatency : interactiveLatency))},
        {"latencyOf", interactiveLatency.empty() ? "all frames" : "interactive frames"},
        {"timeToFinalMs", toJson(summarize(timesToFinal))},
        {"stillPeriods", stillPeriods},
        {"stillPeriodsFinal", reached},
        {"lastInputFinal", log.lastFinal},
        {"bytes", bytes},
        {"bytesPerSecond", double(bytes) / spanS},
        {"errors", {{"count", log.errors.size()}, {"messages", log.errors}}},
        {"notices", log.notices},
    };
    if (log.lastTimeToFinalMs >= 0) stats["lastTimeToFinalMs"] = log.lastTimeToFinalMs;
    return stats;
}

std::string summaryTable(const json& s) {
    char line[256];
    std::string out;
    auto add = [&](const char* format, auto... values) {
        std::snprintf(line, sizeof line, format, values...);
        out += line;
    };
    const json& frames = s["frames"];
    const json& latency = s["latencyMs"];
    const json& ttf = s["timeToFinalMs"];
    add("svr-client replay of %s: %zu steps over %.2f s, %dx%d, dataset %s\n",
        s["path"].get<std::string>().c_str(), s["steps"].get<std::size_t>(),
        s["pathMs"].get<double>() / 1000, s["size"][0].get<int>(), s["size"][1].get<int>(),
        s["dataset"].get<std::string>().c_str());
    add("  %-14s %zu (interactive %d, refine %d, final %d; %lld replaced by newer ones on the "
        "server)\n",
        "frames", frames["total"].get<std::size_t>(), frames["interactive"].get<int>(),
        frames["refine"].get<int>(), frames["final"].get<int>(),
        frames["droppedByServer"].get<long long>());
    add("  %-14s %.1f over %.2f s\n", "fps", s["fps"].get<double>(),
        s["durationMs"].get<double>() / 1000);
    add("  %-14s p50 %.1f  p95 %.1f  p99 %.1f  max %.1f ms (%zu %s)\n", "latency",
        latency["p50"].get<double>(), latency["p95"].get<double>(), latency["p99"].get<double>(),
        latency["max"].get<double>(), latency["count"].get<std::size_t>(),
        s["latencyOf"].get<std::string>().c_str());
    add("  %-14s p50 %.1f  max %.1f ms (%d of %zu still periods reached a final frame)",
        "time to final", ttf["p50"].get<double>(), ttf["max"].get<double>(),
        s["stillPeriodsFinal"].get<int>(), s["stillPeriods"].size());
    if (s.contains("lastTimeToFinalMs"))
        add("; after the last input %.1f ms", s["lastTimeToFinalMs"].get<double>());
    out += "\n";
    add("  %-14s %.1f kB/s (%.1f kB)\n", "received", s["bytesPerSecond"].get<double>() / 1024,
        s["bytes"].get<double>() / 1024);
    add("  %-14s %zu\n", "errors", s["errors"]["count"].get<std::size_t>());
    return out;
}

} // namespace svr::client
