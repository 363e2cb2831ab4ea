// Input-to-frame latency of one stream session, measured by a client over loopback (issue 10):
// a running svr-server on --port, one WebSocket session on --dataset. Two modes, each a table:
//  - pingpong: send one camera update, wait for the interactive frame that answers it (the
//    time from the message's send to the frame's arrival is the latency), N times;
//  - stream: camera updates at --rate Hz for --seconds along an orbit, frames counted as they
//    come (frames/s) with the latency of each (arrival minus the echoed client time).
//
//   stream_bench --port 8080 --dataset ct [--size 800x600] [--quality 80] [--tau 8]
//                [--inputs 200] [--rate 120] [--seconds 5] [--token T]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "core/args.h"
#include "core/error.h"
#include "core/tool_main.h"
#include "stream_client.h"

using namespace svr;
using nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double nowMs(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

// A camera on an orbit round the focal point of the ready message's view.
json cameraAt(const json& view, std::uint64_t seq, double t, double angle) {
    json cam = view["camera"];
    const auto f = cam["focalPoint"].get<std::vector<double>>();
    const auto p = cam["position"].get<std::vector<double>>();
    const double dx = p[0] - f[0], dy = p[1] - f[1];
    const double r = std::sqrt(dx * dx + dy * dy), a0 = std::atan2(dy, dx);
    cam["position"] = {f[0] + r * std::cos(a0 + angle), f[1] + r * std::sin(a0 + angle), p[2]};
    return json{{"type", "camera"}, {"seq", seq}, {"time", t}, {"camera", cam}};
}

void printRow(const char* mode, const std::vector<double>& latency, double fps, std::size_t frames,
              const std::vector<double>& render, const std::vector<double>& encode) {
    std::printf("%-9s %8zu %10.1f %9.2f %9.2f %9.2f %10.2f %10.2f\n", mode, frames, fps, bench::percentile(latency, 0.5),
                bench::percentile(latency, 0.95), bench::percentile(latency, 0.99), bench::median(render), bench::median(encode));
}

int run(int argc, char** argv) {
    Args args(argc, argv);
    const int port = int(args.integer("port", 8080));
    const std::string dataset = args.str("dataset", "ct");
    auto size = parseIntList(args.str("size", "800x600"), 2, "--size");
    const int quality = int(args.integer("quality", 80));
    const double tau = args.number("tau", 8.0);
    const int inputs = int(args.integer("inputs", 200));
    const double rate = args.number("rate", 120.0);
    const double seconds = args.number("seconds", 5.0);
    if (inputs < 1 || rate <= 0 || seconds <= 0) throw Error("--inputs, --rate and --seconds must be positive");

    test::StreamClient client(port);
    // Interactive frames only: no refinement while measuring (stillDelayMs far away).
    json hello{{"type", "hello"}, {"dataset", dataset}, {"view", {{"size", {size[0], size[1]}}}},
               {"settings", {{"tauInteractive", tau}, {"adaptive", false}, {"qualityInteractive", quality},
                             {"stillDelayMs", 60000}}}};
    if (auto token = args.optionalStr("token")) hello["token"] = *token;
    client.send(hello);
    test::StreamMessage ready = client.read();
    if (ready.json.value("type", "") != "ready") throw Error("no ready message: " + ready.json.dump());
    const json view = ready.json["view"];
    const auto t0 = Clock::now();
    client.read(std::chrono::seconds(60)); // the hello's frame: bricks loaded, buffers sized

    std::printf("stream session, %lldx%lld, split tau %.0f, JPEG q%d, dataset %s, port %d\n", (long long)size[0],
                (long long)size[1], tau, quality, dataset.c_str(), port);
    std::printf("%-9s %8s %10s %9s %9s %9s %10s %10s\n", "mode", "frames", "frames/s", "p50 ms", "p95 ms", "p99 ms",
                "render ms", "encode ms");
    std::uint64_t seq = 0;
    {
        std::vector<double> latency, render, encode;
        for (int i = 0; i < inputs + 10; ++i) {
            ++seq;
            const double sent = nowMs(t0);
            client.send(cameraAt(view, seq, sent, 0.05 * double(i)));
            for (;;) {
                test::StreamMessage m = client.read();
                if (m.closed) throw Error("the server closed the stream");
                if (!m.binary || m.json["input"].get<std::uint64_t>() != seq) continue;
                if (i >= 10) { // the first ten warm up
                    latency.push_back(nowMs(t0) - sent);
                    render.push_back(m.json["renderMs"].get<double>());
                    encode.push_back(m.json["encodeMs"].get<double>());
                }
                break;
            }
        }
        double total = 0;
        for (double l : latency) total += l;
        printRow("pingpong", latency, 1000.0 * double(latency.size()) / total, latency.size(), render, encode);
    }
    {
        std::vector<double> latency, render, encode;
        const double start = nowMs(t0), period = 1000.0 / rate;
        double next = start;
        std::size_t frames = 0;
        while (nowMs(t0) < start + seconds * 1000.0) {
            if (nowMs(t0) >= next) {
                ++seq;
                client.send(cameraAt(view, seq, nowMs(t0), 0.01 * double(seq)));
                next += period;
            }
            const double wait = std::max(0.0, next - nowMs(t0));
            try {
                test::StreamMessage m = client.read(std::chrono::milliseconds(std::max(1, int(wait))));
                if (!m.binary) continue;
                ++frames;
                latency.push_back(nowMs(t0) - m.json["clientTime"].get<double>());
                render.push_back(m.json["renderMs"].get<double>());
                encode.push_back(m.json["encodeMs"].get<double>());
            } catch (const test::StreamTimeout&) {
            }
        }
        printRow("stream", latency, double(frames) / seconds, frames, render, encode);
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("stream_bench", argc, argv, run); }
