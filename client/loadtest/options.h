// svr-loadtest's command line: the target URL (loopback unless --allow-remote), the mode
// (stream, --http, --sweep, or the make-path subcommand) and their bounds. Bad options are a
// UsageError: one line, exit code 2.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace svr::loadtest {

struct UsageError : Error {
    using Error::Error;
};

constexpr int kMaxSessions = 256;
constexpr double kMaxDurationS = 600;

struct Target {
    std::string scheme; // "ws" or "http"
    std::string host;   // as given (IPv6 without brackets)
    unsigned short port = 8080;
    bool loopback = false;
    std::string hostHeader() const; // "host:port", IPv6 bracketed
};

// ws://HOST:PORT[/] or http://HOST:PORT[/]; the stream's path is always /api/v1/stream.
Target parseTarget(const std::string& url);
// localhost, 127.0.0.0/8, ::1 (names other than localhost are not resolved: they are remote).
bool isLoopbackHost(const std::string& host);

struct Options {
    Target target;
    std::string dataset;
    int sessions = 2;
    double durationS = 10;
    int width = 512, height = 512;
    std::optional<std::string> pathFile; // absent: an orbit path from the dataset's description
    std::string out;                     // REPORT.json; the chart goes to REPORT.png beside it
    std::string chartFile;
    int chartWidth = 1000, chartHeight = 720;
    std::string token;                                  // --token or SVR_TOKEN
    nlohmann::json settings = nlohmann::json::object(); // the hello's settings
    double staggerMs = 250;                             // session i starts i * stagger later
    double drainS = 5;    // after the duration: the wait for the last final frame
    double timeoutS = 10; // connect, hello, and any wait for an expected frame
    int threads = 1;      // io_context threads
    bool decode = false;  // decode every image (client decode time)
    bool http = false;    // POST /api/v1/render instead of the stream
    std::string httpFormat = "jpeg";
    std::vector<int> sweep; // session counts; empty: one run
    // A sweep's capacity (capacity.h sweepCapacity): every session at least this many
    // interactive frames/s, with the latency's p99 at most this.
    double capacityFps = 30, capacityP99Ms = 33;
    int reconnects = 3;     // outages a session rides through (0: an outage is an error)
    std::string sessionPrefix; // session ids are PREFIX-INDEX (empty: "lt-" and random hex)
    bool quiet = false;
};

// Parses everything after the program name (the make-path subcommand is separate).
Options parseOptions(int argc, char** argv);
const char* usageText();

// "REPORT.json" -> "REPORT.png" (".png" appended when there is no .json).
std::string chartPathFor(const std::string& report);

} // namespace svr::loadtest
