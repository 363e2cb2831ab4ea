// svr-loadtest's HTTP side: one bounded synchronous request (the dataset's description, which
// the default camera path is made from), and --http mode: N keep-alive clients, each with one
// POST /api/v1/render in flight at a time (closed loop), cycling through the path's views for
// the run's duration.
#pragma once

#include <atomic>
#include <map>
#include <string>
#include <vector>

#include <boost/asio/io_context.hpp>
#include <nlohmann/json.hpp>

#include "client/core/camera_path.h"
#include "loadtest/options.h"
#include "loadtest/results.h"

namespace svr::loadtest {

struct HttpReply {
    int status = 0;
    std::string body;
    std::string stats; // X-Svr-Stats
};

// One request on a fresh connection, done within timeoutS; svr::Error saying what failed.
HttpReply httpRequest(const Options& options, const std::string& method, const std::string& path,
                      const std::string& body = "");

// GET /api/v1/datasets/NAME as JSON; svr::Error with the server's message otherwise.
nlohmann::json fetchDescription(const Options& options);

struct HttpRecord {
    double sentMs = 0, latencyMs = 0;
    int status = 0; // 0: no answer (the error says why)
    std::size_t bytes = 0;
    double renderMs = -1, encodeMs = -1, queueMs = -1;
};

struct HttpClientResult {
    int index = 0;
    std::vector<HttpRecord> requests;
    std::vector<ErrorRecord> errors;
    std::uint64_t connections = 0;
};

// The views the path reaches, each the path's views so far merged (JSON merge patch), as
// whole render requests: {"dataset", "format", "size", ...view}.
std::vector<nlohmann::json> renderRequests(const Options& options, const client::CameraPath& path);

// Runs --http mode on `io` (the caller runs it); results are complete when io.run() returns.
// `results` must hold options.sessions entries and outlive the run.
void startHttpClients(boost::asio::io_context& io, const RunContext& run,
                      const std::vector<nlohmann::json>& requests,
                      std::vector<HttpClientResult>& results);

} // namespace svr::loadtest
