// Runs one stream test or one --http test: the sessions (clients) on one io_context with
// Options::threads threads, bounded in time whatever the server does (a guard stops the
// io_context past duration + drain + 2 x timeout), Ctrl-C (SIGINT/SIGTERM) honoured: the first
// asks the sessions to finish (they still report), the second stops at once.
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "client/core/camera_path.h"
#include "loadtest/http_mode.h"
#include "loadtest/options.h"
#include "loadtest/results.h"

namespace svr::loadtest {

// Installs the SIGINT/SIGTERM handlers (once, at start).
void installSignalHandlers();
// True once SIGINT or SIGTERM has come.
bool interrupted();

// When stream session `index` starts, ms after the run's start: index x --stagger, wrapped at
// the path's length (sessions start at different points of its rhythm, none later than one
// path after the first).
double sessionStartDelayMs(const Options& options, const client::CameraPath& path, int index);

struct StreamRun {
    std::vector<SessionResult> sessions;
    double runMs = 0;
};
StreamRun runStream(const Options& options, const client::CameraPath& path);

struct HttpRun {
    std::vector<HttpClientResult> clients;
    double runMs = 0;
};
HttpRun runHttp(const Options& options, const std::vector<nlohmann::json>& requests);

} // namespace svr::loadtest
