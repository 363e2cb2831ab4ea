#include "loadtest/options.h"

#include <algorithm>
#include <cctype>
#include <cstdlib>

#include <boost/asio/ip/address.hpp>

#include "client/core/host_port.h"
#include "core/args.h"

namespace svr::loadtest {

const char* usageText() {
    return R"(svr-loadtest: concurrent stream sessions (or HTTP renders) against svr-server, with a report.

  svr-loadtest ws://HOST:PORT --dataset NAME --sessions N --duration S --out REPORT.json
               [--size WxH] [--path PATH.json] [--settings JSON] [--stagger MS] [--decode]
               [--token T] [--threads N] [--timeout S] [--drain S] [--chart-size WxH]
               [--reconnect N] [--session-prefix P] [--allow-remote] [--quiet]
  svr-loadtest http://HOST:PORT --http --dataset NAME --sessions N --duration S --out R.json
               [--format jpeg|png] [--size WxH] [--path PATH.json] [--token T]
  svr-loadtest ws://HOST:PORT --sweep 1,2,4,8,16,32 --dataset NAME --duration S --out R.json
               [--capacity-fps F] [--capacity-p99 MS] (and the stream options above)
  svr-loadtest make-path --help        (writes the camera paths of client/paths/)

Each stream session connects, says hello (dataset, --size, --settings), waits for the first
final frame (warm-up), then replays the camera path (bursts of interaction, still periods;
looped) until --duration, staggered by --stagger ms per session (every session must start
before --duration ends). Without --path the path is an orbit generated from the dataset's
description. It reports per session and overall: frames/s
(interactive, while input arrives; and overall), input-to-frame latency p50/p95/p99/max of
interactive frames (arrival minus the send time of the input each frame answers), time from a
burst's last input to its final frame, bytes/s, frames by kind, dropped frames (gaps in the
frame numbers), superseded inputs (never answered: newest wins, not errors), errors, and the
server's render/encode/queue medians. REPORT.json and a chart REPORT.png (latency over time,
latency histogram) are written, and a table printed. Ctrl-C stops early and still reports.

  --sessions N     1..256 (default 2)       --duration S   0..600 seconds (default 10)
  --size WxH       view size (512x512)      --path FILE    a camera path (client/paths/*.json)
  --settings JSON  the hello's settings, e.g. '{"stillDelayMs": 150, "qualityInteractive": 55}'
  --decode         decode every JPEG/PNG and report the client's decode time
  --token T        the server's token (default: env SVR_TOKEN)
  --http           POST /api/v1/render from N clients (--format jpeg|png): requests/s, latency
  --sweep LIST     the stream test at each session count, one chart of fps and latency, and
                   the capacity: the most sessions that (with every count below) each held
                   --capacity-fps F interactive frames/s (default 30) with the latency's p99 at
                   most --capacity-p99 MS (default 33) and no errors
  --reconnect N    outages a session rides through (default 3, 0: an outage is an error): a
                   lost stream reconnects, its hello carries the view, the final frame after
                   it is the picture back (reported per session: reconnects, time to picture)
  --session-prefix P  session ids P-0, P-1, ... in the stream URL (?session=ID, what a proxy
                   routes by); default lt- and random hex
  --allow-remote   allow a host that is not loopback (refused otherwise)
Exit: 0 the report was written, 1 the run failed, 2 bad options.
)";
}

std::string Target::hostHeader() const {
    return client::hostHeader(host, port);
}

bool isLoopbackHost(const std::string& host) {
    if (host == "localhost") return true;
    boost::system::error_code ec;
    const auto address = boost::asio::ip::make_address(host, ec);
    return !ec && address.is_loopback();
}

Target parseTarget(const std::string& url) {
    Target t;
    const auto sep = url.find("://");
    if (sep == std::string::npos)
        throw UsageError("the target '" + url +
                         "' is not a URL: give ws://HOST:PORT (or http://HOST:PORT)");
    t.scheme = url.substr(0, sep);
    if (t.scheme != "ws" && t.scheme != "http")
        throw UsageError("the target '" + url + "': only ws:// and http:// are supported (no TLS)");
    std::string rest = url.substr(sep + 3);
    const auto slash = rest.find('/');
    if (slash != std::string::npos) {
        const std::string path = rest.substr(slash);
        if (path != "/" && path != "/api/v1/stream")
            throw UsageError("the target '" + url + "': give the server's root, not a path");
        rest = rest.substr(0, slash);
    }
    try {
        const client::HostPort hp = client::parseAuthority(rest, url);
        t.host = hp.host;
        if (hp.port) t.port = *hp.port;
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
    t.loopback = isLoopbackHost(t.host);
    return t;
}

std::string chartPathFor(const std::string& report) {
    const std::string ext = ".json";
    if (report.size() > ext.size() &&
        report.compare(report.size() - ext.size(), ext.size(), ext) == 0)
        return report.substr(0, report.size() - ext.size()) + ".png";
    return report + ".png";
}

namespace {

std::vector<int> parseSweep(const std::string& text) {
    std::vector<int> counts;
    std::size_t start = 0;
    while (start <= text.size()) {
        const auto comma = text.find(',', start);
        const std::string part =
            text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
        const std::int64_t n = parseInteger(part, "--sweep");
        if (n < 1 || n > kMaxSessions) throw UsageError("--sweep: session counts must be 1..256");
        counts.push_back(int(n));
        if (comma == std::string::npos) break;
        start = comma + 1;
    }
    if (counts.size() > 16) throw UsageError("--sweep: at most 16 session counts");
    if (!std::is_sorted(counts.begin(), counts.end()) ||
        std::adjacent_find(counts.begin(), counts.end()) != counts.end())
        throw UsageError("--sweep: give increasing session counts, like 1,2,4,8");
    return counts;
}

void parseSize(const std::string& text, const char* what, int& w, int& h, int lo, int hi) {
    const auto v = parseIntList(text, 2, what);
    if (v[0] < lo || v[1] < lo || v[0] > hi || v[1] > hi)
        throw UsageError(std::string(what) + ": each side must be " + std::to_string(lo) + ".." +
                         std::to_string(hi));
    w = int(v[0]);
    h = int(v[1]);
}

Options parse(int argc, char** argv) {
    Args args(argc, argv, {"help", "decode", "http", "allow-remote", "quiet"});
    args.allowOnly({"help",     "decode",   "http",      "allow-remote", "quiet",   "dataset",
                    "sessions", "duration", "size",      "path",         "out",     "o",
                    "token",    "settings", "stagger",   "drain",        "timeout", "threads",
                    "format",   "sweep",    "chart-size",   "reconnect", "session-prefix",
                    "capacity-fps", "capacity-p99"});
    Options o;
    const auto& pos = args.positionals();
    if (pos.size() != 1)
        throw UsageError("give one target URL, like ws://127.0.0.1:8080 (see --help)");
    o.target = parseTarget(pos[0]);
    if (!o.target.loopback && !args.flag("allow-remote"))
        throw UsageError(
            "'" + o.target.host +
            "' is not a loopback address: a load test of another machine needs --allow-remote");
    o.dataset = args.required("dataset");
    o.http = args.flag("http");
    if (args.has("sweep")) o.sweep = parseSweep(args.required("sweep"));
    if (o.http && !o.sweep.empty())
        throw UsageError("--sweep runs the stream test; it does not combine with --http");
    if ((args.has("capacity-fps") || args.has("capacity-p99")) && o.sweep.empty())
        throw UsageError("--capacity-fps and --capacity-p99 are a sweep's bar: give --sweep");
    o.capacityFps = args.number("capacity-fps", o.capacityFps);
    if (!(o.capacityFps > 0) || o.capacityFps > 1000) throw UsageError("--capacity-fps must be in (0, 1000]");
    o.capacityP99Ms = args.number("capacity-p99", o.capacityP99Ms);
    if (!(o.capacityP99Ms > 0) || o.capacityP99Ms > 60000)
        throw UsageError("--capacity-p99 must be in (0, 60000] ms");
    o.sessions = int(args.integer("sessions", o.sweep.empty() ? 2 : o.sweep.back()));
    if (o.sessions < 1 || o.sessions > kMaxSessions) throw UsageError("--sessions must be 1..256");
    o.durationS = args.number("duration", 10);
    if (!(o.durationS > 0) || o.durationS > kMaxDurationS)
        throw UsageError("--duration must be in (0, 600] seconds");
    if (args.has("size")) parseSize(args.required("size"), "--size", o.width, o.height, 1, 4096);
    if (args.has("chart-size"))
        parseSize(args.required("chart-size"), "--chart-size", o.chartWidth, o.chartHeight, 320,
                  4096);
    o.pathFile = args.optionalStr("path");
    o.out = args.has("out") ? args.required("out") : args.str("o", "");
    if (o.out.empty()) throw UsageError("missing option --out REPORT.json");
    o.chartFile = chartPathFor(o.out);
    if (auto t = args.optionalStr("token")) {
        o.token = *t;
    } else if (const char* env = std::getenv("SVR_TOKEN")) {
        o.token = env;
    }
    if (auto s = args.optionalStr("settings")) {
        o.settings = nlohmann::json::parse(*s, nullptr, false);
        if (o.settings.is_discarded() || !o.settings.is_object())
            throw UsageError("--settings must be a JSON object, like '{\"stillDelayMs\": 150}'");
    }
    o.staggerMs = args.number("stagger", o.staggerMs);
    o.drainS = args.number("drain", o.drainS);
    o.timeoutS = args.number("timeout", o.timeoutS);
    if (o.staggerMs < 0 || o.staggerMs > 60000) throw UsageError("--stagger must be 0..60000 ms");
    if (o.drainS < 0 || o.drainS > 60) throw UsageError("--drain must be 0..60 s");
    if (o.timeoutS < 0.1 || o.timeoutS > 120) throw UsageError("--timeout must be 0.1..120 s");
    o.threads = int(args.integer("threads", 1));
    if (o.threads < 1 || o.threads > 8) throw UsageError("--threads must be 1..8");
    o.decode = args.flag("decode");
    o.httpFormat = args.str("format", "jpeg");
    if (o.httpFormat != "jpeg" && o.httpFormat != "png")
        throw UsageError("--format must be jpeg or png");
    if (args.has("format") && !o.http)
        throw UsageError("--format is for --http (stream frames are the server's choice)");
    o.quiet = args.flag("quiet");
    o.reconnects = int(args.integer("reconnect", o.reconnects));
    if (o.reconnects < 0 || o.reconnects > 100) throw UsageError("--reconnect must be 0..100");
    o.sessionPrefix = args.str("session-prefix", "");
    for (char c : o.sessionPrefix)
        if (!std::isalnum((unsigned char)c) && c != '-' && c != '_' && c != '.')
            throw UsageError("--session-prefix: letters, digits, '-', '_' and '.' only");
    if (o.sessionPrefix.size() > 64) throw UsageError("--session-prefix: at most 64 characters");
    return o;
}

} // namespace

Options parseOptions(int argc, char** argv) {
    try {
        return parse(argc, argv);
    } catch (const UsageError&) {
        throw;
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
}

} // namespace svr::loadtest
