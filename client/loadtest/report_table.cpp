// The tables svr-loadtest prints after a run, from the report's JSON.
#include <cstdio>

#include "loadtest/report.h"

namespace svr::loadtest {

using nlohmann::json;

namespace {

void streamRow(const char* name, const json& j) {
    const json& l = j["latencyMs"];
    const json& f = j["timeToFinalMs"];
    std::printf(
        "%-8s %7.0f %8.1f %6.1f %7.1f %7.1f %7.1f %7.1f %8.0f %8.0f %7.2f %7.0f %8.0f %6d\n", name,
        j["frames"]["total"].get<double>(), j["fpsInteractive"].get<double>(),
        j["fps"].get<double>(), l["p50"].get<double>(), l["p95"].get<double>(),
        l["p99"].get<double>(), l["max"].get<double>(), f["p50"].get<double>(),
        f["max"].get<double>(), j["bytesPerSecond"].get<double>() / 1e6,
        j["framesDropped"].get<double>(), j["inputsSuperseded"].get<double>(),
        j["errors"]["count"].get<int>());
}

} // namespace

void printStreamTable(const json& r) {
    const json& c = r["config"];
    std::printf("svr-loadtest: %d session(s) x %.1f s on %s, %s, %s\n", c["sessions"].get<int>(),
                c["durationS"].get<double>(), c["dataset"].get<std::string>().c_str(),
                c["size"].get<std::string>().c_str(), c["target"].get<std::string>().c_str());
    std::printf("%-8s %7s %8s %6s %7s %7s %7s %7s %8s %8s %7s %7s %8s %6s\n", "session", "frames",
                "int.fps", "fps", "p50 ms", "p95 ms", "p99 ms", "max ms", "final50", "finalmax",
                "MB/s", "dropped", "supersed", "errors");
    for (const auto& s : r["sessions"])
        streamRow(("#" + std::to_string(s["index"].get<int>())).c_str(), s);
    streamRow("overall", r["overall"]);
    const json& p = r["profile"];
    std::printf("median interactive frame: latency %.1f ms = queue %.1f + render %.1f + encode "
                "%.1f + rest %.1f ms "
                "(wait for the frame in flight, send, network, client)",
                p["latencyMsP50"].get<double>(), p["queueMsP50"].get<double>(),
                p["renderMsP50"].get<double>(), p["encodeMsP50"].get<double>(),
                p["restMsP50"].get<double>());
    if (r["overall"]["client"]["decodeMs"]["count"].get<int>() > 0)
        std::printf("; client decode %.2f ms", p["decodeMsP50"].get<double>());
    std::printf("\n");
    std::printf("every input (superseded ones too) until a frame shows it or a newer one: p50 %.1f "
                "ms, p95 %.1f ms\n",
                p["inputLatencyMsP50"].get<double>(), p["inputLatencyMsP95"].get<double>());
    std::printf("median time to final %.0f ms: %.0f refinement passes (tau halving from the "
                "interactive tau %.1f) "
                "taking %.0f ms on the server, the final's render %.0f ms; %d of %d bursts had no "
                "final before the "
                "next input\n",
                p["timeToFinalMsP50"].get<double>(), p["refinePassesP50"].get<double>(),
                p["tauInteractiveP50"].get<double>(), p["refineServerMsP50"].get<double>(),
                p["finalRenderMsP50"].get<double>(), r["overall"]["finalsMissing"].get<int>(),
                r["overall"]["bursts"].get<int>());
    const json& o = r["overall"];
    if (o["sessionsPerServer"].size() > 1 || o["reconnects"].get<int>() > 0) {
        std::printf("sessions by server:");
        for (const auto& [server, n] : o["sessionsPerServer"].items())
            std::printf(" %s %d", server.c_str(), n.get<int>());
        std::printf("\n");
    }
    if (o["reconnects"].get<int>() > 0) {
        const json& first = o["reconnectFirstFrameMs"];
        const json& final = o["reconnectFinalMs"];
        std::printf("reconnects: %d; from the lost server to the first frame p50 %.0f ms (max "
                    "%.0f), to the final frame p50 %.0f ms (max %.0f; %d of them)\n",
                    o["reconnects"].get<int>(), first["p50"].get<double>(),
                    first["max"].get<double>(), final["p50"].get<double>(),
                    final["max"].get<double>(), final["count"].get<int>());
    }
    const json& e = o["errors"];
    for (const auto& first : e["first"])
        std::printf("error: %s: %s\n", first["kind"].get<std::string>().c_str(),
                    first["message"].get<std::string>().c_str());
}

void printHttpTable(const json& r) {
    const json& o = r["overall"];
    const json& l = o["latencyMs"];
    std::printf("svr-loadtest --http: %d client(s) x %.1f s on %s\n",
                int(o["clients"].get<double>()), r["config"]["durationS"].get<double>(),
                r["config"]["dataset"].get<std::string>().c_str());
    std::printf("%9s %8s %7s %7s %7s %7s %9s %9s %6s  %s\n", "requests", "req/s", "p50 ms",
                "p95 ms", "p99 ms", "max ms", "render50", "encode50", "errors", "statuses");
    std::printf("%9.0f %8.2f %7.1f %7.1f %7.1f %7.1f %9.1f %9.1f %6d  %s\n",
                o["requests"].get<double>(), o["requestsPerSecond"].get<double>(),
                l["p50"].get<double>(), l["p95"].get<double>(), l["p99"].get<double>(),
                l["max"].get<double>(), o["server"]["renderMsP50"].get<double>(),
                o["server"]["encodeMsP50"].get<double>(), o["errors"]["count"].get<int>(),
                o["statusCounts"].dump().c_str());
    if (o.contains("note")) std::printf("note: %s\n", o["note"].get<std::string>().c_str());
}

void printSweepTable(const json& sweep) {
    std::printf("svr-loadtest --sweep\n%8s %8s %9s %8s %8s %8s %9s %6s\n", "sessions", "int.fps",
                "min fps", "p50 ms", "p99 ms", "final50", "aggr.fps", "errors");
    for (const auto& run : sweep["runs"]) {
        const json& o = run["overall"];
        std::printf("%8d %8.1f %9.1f %8.1f %8.1f %8.0f %9.1f %6d\n", o["sessions"].get<int>(),
                    o["fpsInteractive"].get<double>(), o["fpsInteractiveMin"].get<double>(),
                    o["latencyMs"]["p50"].get<double>(), o["latencyMs"]["p99"].get<double>(),
                    o["timeToFinalMs"]["p50"].get<double>(), o["fpsAggregate"].get<double>(),
                    o["errors"]["count"].get<int>());
    }
    if (!sweep.contains("capacity")) return;
    const json& c = sweep["capacity"];
    std::printf("capacity: %d%s session(s) (each >= %g interactive fps, p99 <= %g ms, no errors)%s\n",
                c["sessions"].get<int>(), c["atLimit"].get<bool>() ? "+" : "", c["fps"].get<double>(),
                c["p99Ms"].get<double>(),
                c["atLimit"].get<bool>() ? "; the sweep's largest count passed: sweep further" : "");
}

} // namespace svr::loadtest
