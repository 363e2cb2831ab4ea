#include "client/viewer/client_options.h"

#include <cstdio>
#include <random>

#include "client/core/host_port.h"

#include "core/args.h"
#include "core/error.h"

namespace svr::client {

const char* const kClientUsage =
    "usage: svr-client ws://HOST:PORT --dataset NAME [--token T] [--size WxH]\n"
    "                  [--method split|nearest|linear] [--still-format jpeg|png] [--timeout S]\n"
    "                  [--screenshot FILE.png [--exit-after-screenshot]]\n"
    "       svr-client ws://HOST:PORT --dataset NAME --headless --path PATH.json --out DIR\n"
    "                  [--size WxH] [--timeout S] [--quiet]\n"
    "\n"
    "A window showing the stream of svr-server (docs/PROTOCOL.md): left drag orbits, right,\n"
    "middle or shift drag pans, the wheel zooms; m method, [ ] halve/double tau, 1-5 presets,\n"
    "r reset, a p l s i / shift+r anatomical views, h help, q or Esc quits.\n"
    "--headless replays a camera path (a JSON array of {timeMs, view, interaction} steps) in\n"
    "real time without a window, writes every frame to DIR/frame-NNNNNN.jpg|png and\n"
    "DIR/stats.json, and prints a summary. The token may come from SVR_TOKEN instead of --token.\n"
    "Exit codes: 0 ok, 1 runtime failure (server unreachable or gone, timeout), 2 bad options.\n";

std::string newSessionId() {
    std::random_device random;
    char text[24];
    std::snprintf(text, sizeof text, "c-%08x%08x", unsigned(random()), unsigned(random()));
    return text;
}

ServerAddress parseServerUrl(const std::string& url) {
    const std::string scheme = "ws://";
    if (url.rfind("wss://", 0) == 0)
        throw Error("'" + url + "': wss:// is not supported (no TLS in svr-client); use ws://");
    if (url.rfind(scheme, 0) != 0)
        throw Error("'" + url + "': the server is a ws:// URL, e.g. ws://127.0.0.1:8080");
    std::string rest = url.substr(scheme.size());
    ServerAddress a;
    const auto slash = rest.find('/');
    std::string path = slash == std::string::npos ? "" : rest.substr(slash);
    std::string authority = rest.substr(0, slash);
    if (authority.empty()) throw Error("'" + url + "': no host (ws://HOST:PORT)");
    const HostPort hp = parseAuthority(authority, url);
    a.host = hp.host;
    if (hp.port) a.port = *hp.port;
    // The stream's path, or nothing: a prefix before /api/v1/stream is a reverse proxy's.
    const std::string stream = "/api/v1/stream";
    while (!path.empty() && path.back() == '/')
        path.pop_back();
    if (path.size() >= stream.size() &&
        path.compare(path.size() - stream.size(), stream.size(), stream) == 0)
        path.erase(path.size() - stream.size());
    if (path.find_first_of("?#") != std::string::npos)
        throw Error("'" + url + "': no query or fragment in the URL (the token goes in --token)");
    a.prefix = path;
    return a;
}

std::string ServerAddress::hostHeader() const {
    return client::hostHeader(host, port);
}

namespace {

void parseSize(const std::string& text, ClientOptions& o) {
    const auto v = parseIntList(text, 2, "--size");
    if (v[0] < 1 || v[1] < 1 || v[0] > 4096 || v[1] > 4096)
        throw Error("--size " + text + ": width and height must be 1..4096 (e.g. --size 800x600)");
    o.width = int(v[0]);
    o.height = int(v[1]);
    o.sizeGiven = true;
}

} // namespace

ClientOptions parseClientOptions(int argc, const char* const* argv, const char* environmentToken) {
    Args args(argc, argv, {"help", "headless", "exit-after-screenshot", "quiet"});
    ClientOptions o;
    if (args.has("help")) {
        o.help = true;
        return o;
    }
    args.allowOnly({"help", "headless", "exit-after-screenshot", "quiet", "dataset", "token",
                    "size", "method", "still-format", "timeout", "screenshot", "path", "out"});
    if (args.positionals().empty())
        throw Error(
            "the server's URL is missing: svr-client ws://HOST:PORT --dataset NAME (see --help)");
    if (args.positionals().size() > 1)
        throw Error("unexpected argument '" + args.positionals()[1] + "' (one server URL only)");
    o.server = parseServerUrl(args.positionals()[0]);
    o.server.sessionId = newSessionId();
    if (!args.has("dataset"))
        throw Error("--dataset NAME is required (GET /api/v1/datasets lists the names)");
    o.dataset = args.required("dataset");
    if (o.dataset.empty()) throw Error("--dataset must not be empty");
    if (auto token = args.optionalStr("token")) {
        if (token->empty()) throw Error("--token must not be empty (leave it out for no token)");
        o.token = *token;
    } else if (environmentToken && *environmentToken) {
        o.token = environmentToken;
    }
    if (auto size = args.optionalStr("size")) parseSize(*size, o);
    o.method = args.str("method", "");
    if (!o.method.empty() && o.method != "split" && o.method != "nearest" && o.method != "linear")
        throw Error("--method '" + o.method + "': use split, nearest or linear");
    o.stillFormat = args.str("still-format", "jpeg");
    if (o.stillFormat != "jpeg" && o.stillFormat != "png")
        throw Error("--still-format '" + o.stillFormat + "': use jpeg or png");
    o.timeoutS = args.number("timeout", o.timeoutS);
    if (!(o.timeoutS > 0 && o.timeoutS <= 3600))
        throw Error("--timeout must be 0 < S <= 3600 seconds");
    o.headless = args.flag("headless");
    o.quiet = args.flag("quiet");
    o.screenshot = args.str("screenshot", "");
    o.exitAfterScreenshot = args.flag("exit-after-screenshot");
    o.pathFile = args.str("path", "");
    o.outDir = args.str("out", "");
    if (o.headless) {
        if (o.pathFile.empty())
            throw Error("--headless needs --path PATH.json (the camera path to replay)");
        if (o.outDir.empty())
            throw Error("--headless needs --out DIR (where frames and stats.json go)");
        if (!o.screenshot.empty())
            throw Error(
                "--screenshot needs the window: leave out --headless (frames are in --out)");
        if (!o.sizeGiven) o.width = 512, o.height = 512;
    } else {
        if (!o.pathFile.empty() || !o.outDir.empty())
            throw Error("--path and --out are for --headless replays; add --headless");
        if (o.quiet) throw Error("--quiet is for --headless replays; add --headless");
        if (o.exitAfterScreenshot && o.screenshot.empty())
            throw Error("--exit-after-screenshot needs --screenshot FILE.png");
    }
    return o;
}

} // namespace svr::client
