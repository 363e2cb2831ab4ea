// svr-loadtest: N concurrent stream sessions (or HTTP clients) against svr-server, replaying
// camera paths; writes REPORT.json, a chart REPORT.png and prints a table (see --help).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>

#include "client/core/camera_path.h"
#include "core/tool_main.h"
#include "loadtest/capacity.h"
#include "loadtest/chart.h"
#include "loadtest/http_mode.h"
#include "loadtest/make_path.h"
#include "loadtest/options.h"
#include "loadtest/report.h"
#include "loadtest/runner.h"

using namespace svr;
using namespace svr::loadtest;
using nlohmann::json;

namespace {

std::string utcNow() {
    const std::time_t t = std::time(nullptr);
    std::tm tm{};
    gmtime_r(&t, &tm);
    char buffer[32];
    std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%SZ", &tm);
    return buffer;
}

// The camera path: --path, or an orbit made from the dataset's description.
client::CameraPath loadPath(const Options& o, std::string& source) {
    if (o.pathFile) {
        source = *o.pathFile;
        try {
            return client::loadCameraPath(*o.pathFile);
        } catch (const Error& e) {
            throw UsageError(e.what());
        }
    }
    source = "orbit from the dataset's description (4 bursts of 60 steps at 16 ms, 45 degrees "
             "each, 1.2 s still)";
    return client::orbitPath(client::datasetFrameFromDescription(fetchDescription(o), o.dataset));
}

json configJson(const Options& o, const client::CameraPath& path, const std::string& source) {
    return {{"target", o.target.scheme + "://" + o.target.hostHeader()},
            {"dataset", o.dataset},
            {"sessions", o.sessions},
            {"durationS", o.durationS},
            {"size", std::to_string(o.width) + "x" + std::to_string(o.height)},
            {"path", source},
            {"pathSteps", path.steps.size()},
            {"pathViews", path.viewCount()},
            {"pathDurationMs", path.durationMs()},
            {"staggerMs", o.staggerMs},
            {"settings", o.settings},
            {"decode", o.decode},
            {"threads", o.threads},
            {"timeoutS", o.timeoutS},
            {"drainS", o.drainS},
            {"startedAt", utcNow()},
            {"interrupted", false},
            {"chart", {{"file", o.chartFile}, {"width", o.chartWidth}, {"height", o.chartHeight}}}};
}

std::string titleOf(const Options& o, const std::string& what) {
    return "svr-loadtest " + what + ": " + o.dataset + " " + std::to_string(o.width) + "x" +
           std::to_string(o.height) + ", " + std::to_string(int(o.durationS)) + " s";
}

json oneStreamRun(const Options& o, const client::CameraPath& path, const std::string& source,
                  bool chart) {
    StreamRun run = runStream(o, path);
    json config = configJson(o, path, source);
    config["interrupted"] = interrupted();
    json report = streamReport(o, config, run.sessions, run.runMs);
    if (chart)
        writeRunChart(o.chartFile, o.chartWidth, o.chartHeight,
                      titleOf(o, std::to_string(o.sessions) + " session(s)"), run.sessions);
    return report;
}

// A stream session that would start after --duration has ended replays nothing and counts as
// a session at 0 frames/s: the harness, not the server, would be measured. Refused.
void checkEverySessionStarts(const Options& o, const client::CameraPath& path) {
    const int sessions = o.sweep.empty() ? o.sessions : o.sweep.back();
    double latest = 0;
    int last = 0;
    for (int i = 0; i < sessions; ++i) {
        const double delay = sessionStartDelayMs(o, path, i);
        if (delay > latest) {
            latest = delay;
            last = i;
        }
    }
    if (latest < o.durationS * 1000) return;
    char text[256];
    std::snprintf(text, sizeof text,
                  "session %d would start %.1f s in (--stagger %g ms apart), after --duration %g s "
                  "has ended: give a longer --duration or a smaller --stagger",
                  last, latest / 1000, o.staggerMs, o.durationS);
    throw UsageError(text);
}

int finish(double good, const std::string& out) {
    if (good > 0) return 0;
    std::fprintf(stderr, "svr-loadtest: nothing was measured; the errors are in %s\n", out.c_str());
    return 1;
}

int run(int argc, char** argv) {
    if (argc >= 2 && std::strcmp(argv[1], "make-path") == 0)
        return makePathCommand(argc - 1, argv + 1);
    for (int i = 1; i < argc; ++i)
        if (std::strcmp(argv[i], "--help") == 0 || std::strcmp(argv[i], "-h") == 0) {
            std::fputs(usageText(), stdout);
            return 0;
        }
    Options o;
    client::CameraPath path;
    std::string source;
    try {
        o = parseOptions(argc, argv);
        installSignalHandlers();
        path = loadPath(o, source);
        if (!o.http) checkEverySessionStarts(o, path);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "svr-loadtest: %s\n", e.what());
        return 2;
    }
    if (o.http) {
        HttpRun run = runHttp(o, renderRequests(o, path));
        json config = configJson(o, path, source);
        config["interrupted"] = interrupted();
        config.erase("chart");
        const json report = httpReport(o, config, run.clients, run.runMs);
        writeJson(o.out, report);
        if (!o.quiet) printHttpTable(report);
        return finish(report["overall"]["requestsOk"].get<double>(), o.out);
    }
    if (o.sweep.empty()) {
        const json report = oneStreamRun(o, path, source, true);
        writeJson(o.out, report);
        if (!o.quiet) printStreamTable(report);
        return finish(report["overall"]["frames"]["total"].get<double>(), o.out);
    }
    std::vector<json> runs;
    for (int n : o.sweep) {
        if (interrupted()) break;
        Options one = o;
        one.sessions = n;
        runs.push_back(oneStreamRun(one, path, source, false));
        if (!o.quiet) std::printf("sweep: %d session(s) done\n", n);
    }
    json sweep{{"tool", "svr-loadtest"},
               {"mode", "sweep"},
               {"config", configJson(o, path, source)},
               {"runs", runs}};
    sweep["config"]["sweep"] = o.sweep;
    sweep["config"]["interrupted"] = interrupted();
    sweep["capacity"] = sweepCapacity(runs, o.capacityFps, o.capacityP99Ms);
    writeSweepChart(o.chartFile, o.chartWidth, o.chartHeight, titleOf(o, "sweep"), runs);
    writeJson(o.out, sweep);
    if (!o.quiet) printSweepTable(sweep);
    double frames = 0;
    for (const auto& r : runs)
        frames += r["overall"]["frames"]["total"].get<double>();
    return finish(frames, o.out);
}

} // namespace

int main(int argc, char** argv) {
    return svr::runTool("svr-loadtest", argc, argv, run);
}
