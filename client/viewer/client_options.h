// svr-client's command line: the server's ws:// URL, the dataset, and either a window (with an
// optional screenshot) or a headless replay of a camera path. Bad options are svr::Error with
// one line saying what to type instead (main exits 2).
#pragma once

#include <string>

namespace svr::client {

// ws://HOST[:PORT][/PREFIX/api/v1/stream]: where the stream and the HTTP API are.
struct ServerAddress {
    std::string host;
    unsigned short port = 80;
    std::string prefix; // "" or "/svr": before /api/v1 (a reverse proxy's)
    std::string sessionId; // ?session= on the stream URL, what a proxy keeps the session on one server by
    std::string streamPath() const {
        return prefix + "/api/v1/stream" + (sessionId.empty() ? "" : "?session=" + sessionId);
    }
    std::string hostHeader() const; // "host:port", IPv6 bracketed
};

// "c-" and 16 random hex digits: this client's stream session id.
std::string newSessionId();

// Throws svr::Error for anything but ws:// URLs (wss needs TLS, which svr-client does not do).
ServerAddress parseServerUrl(const std::string& url);

struct ClientOptions {
    ServerAddress server;
    std::string dataset;
    std::string token;             // --token, else SVR_TOKEN; sent in the hello only
    int width = 960, height = 640; // --size: the window's, or the headless viewport
    bool sizeGiven = false;
    std::string method;               // --method: "" keeps the server's default
    std::string stillFormat = "jpeg"; // --still-format jpeg|png
    double timeoutS = 30;             // --timeout: connection and final-frame waits
    // Window mode.
    std::string screenshot; // --screenshot FILE.png
    bool exitAfterScreenshot = false;
    // Headless replay.
    bool headless = false;
    std::string pathFile; // --path PATH.json
    std::string outDir;   // --out DIR
    bool quiet = false;   // --quiet: no summary table
    bool help = false;
};

extern const char* const kClientUsage;

// argv as main gets it; `environmentToken` is getenv("SVR_TOKEN") (may be null).
ClientOptions parseClientOptions(int argc, const char* const* argv, const char* environmentToken);

} // namespace svr::client
