// Many sessions on one renderer (issue 9): S sessions, each a thread with its own context and
// its own output buffer, render seeded random orbit views of one dataset at once. Prints the
// aggregate frames per second for each S against one session alone (the ratio), frame time
// percentiles, and for one session the whole frame by output kind (RGBA in a vector, RGBA in
// pinned memory, YCbCr 4:2:0 planes in pinned memory). On the GPU also the device memory used.
//
//   session_bench [--dataset DIR | --phantom phantom:ct:512x512x400] [--work DIR]
//                 [--backend cpu|cuda] [--size 800x600] [--tau 8] [--sessions 1,2]
//                 [--frames 40] [--views 16] [--pool-mb 4096] [--threads 0]
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include "bench_stats.h"
#include "builder/octree_builder.h"
#include "core/args.h"
#include "core/error.h"
#include "core/tool_main.h"
#include "phantoms/phantom.h"
#include "render/renderer.h"
#include "store/brick_store.h"
#if defined(SVR_BENCH_WITH_CUDA)
#include <cuda_runtime.h>
#include "cuda/cuda_renderer.h"
#include "cuda/device_check.h"
#endif

using namespace svr;
using svr::bench::median;

namespace {

using Clock = std::chrono::steady_clock;

double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

std::vector<View> splitViews(const VolumeInfo& volume, int count, int width, int height, float tau) {
    std::vector<View> views = bench::randomOrbitViews(volume, count, width, height);
    for (View& v : views) {
        v.tolerance = tau;
        v.method = Method::Split;
    }
    return views;
}

// One session's output: YCbCr planes (or RGBA) in the renderer's host memory.
struct SessionOutput {
    HostBuffer buffer;
    FrameOutput output;
    SessionOutput(Renderer& renderer, int w, int h, PixelFormat format) {
        const std::size_t bytes = format == PixelFormat::Yuv420
                                      ? lumaBytes(w, h) + 2 * chromaBytes(w, h)
                                      : std::size_t(w) * std::size_t(h) * 4;
        buffer = renderer.allocateHost(bytes);
        output.format = format;
        if (format == PixelFormat::Yuv420) {
            output.planes[0] = buffer.data();
            output.planes[1] = output.planes[0] + lumaBytes(w, h);
            output.planes[2] = output.planes[1] + chromaBytes(w, h);
        } else {
            output.rgba = buffer.data();
        }
    }
};

struct RunResult {
    double seconds = 0;
    std::vector<double> frameMs, traceMs;
    int frames = 0, notFinal = 0;
};

RunResult runSessions(Renderer& renderer, BrickProvider& provider, const std::vector<View>& views,
                      int sessions, int frames) {
    const int w = views[0].width, h = views[0].height;
    std::vector<std::unique_ptr<FrameContext>> contexts;
    std::vector<std::unique_ptr<SessionOutput>> outputs;
    for (int s = 0; s < sessions; ++s) {
        contexts.push_back(renderer.makeContext());
        outputs.push_back(std::make_unique<SessionOutput>(renderer, w, h, PixelFormat::Yuv420));
        // Warm: every view once, so bricks are resident and buffers sized.
        for (const View& v : views) renderer.render(*contexts.back(), provider, v, {}, outputs.back()->output);
    }
    std::vector<RunResult> per(static_cast<std::size_t>(sessions));
    std::atomic<int> ready{0};
    std::atomic<bool> go{false};
    std::vector<std::thread> threads;
    for (int s = 0; s < sessions; ++s)
        threads.emplace_back([&, s] {
            RunResult& r = per[std::size_t(s)];
            ++ready;
            while (!go) std::this_thread::yield();
            for (int f = 0; f < frames; ++f) {
                const View& v = views[std::size_t(f * 7 + s * 3) % views.size()];
                RenderStats st = renderer.render(*contexts[std::size_t(s)], provider, v, {}, outputs[std::size_t(s)]->output);
                r.frameMs.push_back(st.timeMs);
                r.traceMs.push_back(st.traceMs);
                r.notFinal += !st.final;
            }
        });
    while (ready < sessions) std::this_thread::yield();
    auto t0 = Clock::now();
    go = true;
    for (auto& t : threads) t.join();
    RunResult all;
    all.seconds = msSince(t0) / 1000.0;
    for (const RunResult& r : per) {
        all.frameMs.insert(all.frameMs.end(), r.frameMs.begin(), r.frameMs.end());
        all.traceMs.insert(all.traceMs.end(), r.traceMs.begin(), r.traceMs.end());
        all.notFinal += r.notFinal;
    }
    all.frames = sessions * frames;
    return all;
}

std::size_t deviceUsedBytes() {
#if defined(SVR_BENCH_WITH_CUDA)
    std::size_t freeBytes = 0, total = 0;
    if (cudaMemGetInfo(&freeBytes, &total) != cudaSuccess) return 0;
    return total - freeBytes;
#else
    return 0;
#endif
}

int run(int argc, char** argv) {
    Args args(argc, argv);
    const std::string backend = args.str("backend", "cpu");
    const std::string work = args.str("work", "/tmp/svr-session-bench");
    std::string dir = args.str("dataset", "");
    const std::string spec = args.str("phantom", "phantom:ct:512x512x400");
    auto size = parseIntList(args.str("size", "800x600"), 2, "--size");
    std::vector<std::int64_t> sessionCounts;
    {
        const std::string list = args.str("sessions", "1,2");
        for (std::size_t at = 0; at <= list.size();) {
            std::size_t comma = std::min(list.find(',', at), list.size());
            sessionCounts.push_back(parseInteger(list.substr(at, comma - at), "--sessions"));
            if (sessionCounts.back() < 1) throw Error("--sessions: counts must be >= 1");
            at = comma + 1;
        }
    }
    const int frames = int(args.integer("frames", 40));
    const int viewCount = int(args.integer("views", 16));
    const float tau = float(args.number("tau", 8.0));
    const unsigned threads = unsigned(args.integer("threads", 0));
    if (dir.empty()) {
        dir = work + "/dataset";
        if (!std::filesystem::exists(dir)) {
            std::filesystem::create_directories(work);
            PhantomPtr phantom = createPhantomFromSpec(spec);
            BuildOptions options;
            options.showProgress = false;
            BuildReport r = buildDataset(*phantom, dir, options);
            std::printf("built %s in %.1f s\n", spec.c_str(), r.seconds);
        }
    }
    auto store = BrickStore::open(dir);
    const std::size_t deviceBefore = backend == "cuda" ? deviceUsedBytes() : 0;
    std::unique_ptr<Renderer> renderer;
    std::uint64_t poolBytes = std::uint64_t(args.integer("pool-mb", 4096)) << 20;
#if defined(SVR_BENCH_WITH_CUDA)
    if (backend == "cuda") {
        std::printf("device: %s\n", cuda::describeDevice().c_str());
        cuda::CudaRendererOptions options;
        options.poolBytes = poolBytes;
        renderer = cuda::makeCudaRenderer(options);
    }
#endif
    if (!renderer) renderer = makeRenderer(backend, threads);
    const int w = int(size[0]), h = int(size[1]);
    std::vector<View> views = splitViews(store->volume(), viewCount, w, h, tau);
    std::printf("backend %s, %s, %dx%d, split tau %.0f, %d random orbit views, %u hardware threads\n",
                renderer->name(), dir.c_str(), w, h, tau, viewCount, std::thread::hardware_concurrency());

    // One session, by output kind: the whole render() call, median over the views x 5.
    {
        auto context = renderer->makeContext();
        std::vector<std::uint8_t> vectorRgba(std::size_t(w) * h * 4);
        FrameOutput vectorOut;
        vectorOut.rgba = vectorRgba.data();
        SessionOutput pinnedRgba(*renderer, w, h, PixelFormat::Rgba8);
        SessionOutput pinnedYuv(*renderer, w, h, PixelFormat::Yuv420);
        std::printf("\none session, whole frame by output (median ms; trace = %s):\n%-34s %10s %10s %10s\n",
                    backend == "cuda" ? "kernel, CUDA events" : "ray casting", "output", "frame ms", "trace ms", "ratio");
        double base = 0;
        for (auto [label, out] : {std::pair<const char*, const FrameOutput*>{"RGBA, std::vector (before)", &vectorOut},
                                  {"RGBA, renderer host memory", &pinnedRgba.output},
                                  {"YCbCr 4:2:0, renderer host memory", &pinnedYuv.output}}) {
            for (const View& v : views) renderer->render(*context, *store, v, {}, *out);
            std::vector<double> frame, trace;
            for (int r = 0; r < 5; ++r)
                for (const View& v : views) {
                    RenderStats st = renderer->render(*context, *store, v, {}, *out);
                    frame.push_back(st.timeMs);
                    trace.push_back(st.traceMs);
                }
            const double m = median(frame);
            if (base == 0) base = m;
            std::printf("%-34s %10.3f %10.3f %10.2f\n", label, m, median(trace), m / base);
        }
    }

    std::printf("\nS sessions at once, %d frames each, YCbCr planes in renderer host memory:\n"
                "%8s %10s %12s %10s %10s %10s %10s %9s\n",
                frames, "sessions", "seconds", "frames/s", "÷ 1 alone", "p50 ms", "p99 ms", "trace ms", "not final");
    double alone = 0;
    for (std::int64_t s : sessionCounts) {
        RunResult r = runSessions(*renderer, *store, views, int(s), frames);
        const double fps = double(r.frames) / r.seconds;
        if (alone == 0) alone = fps; // the first row is the baseline
        std::printf("%8lld %10.3f %12.1f %10.2f %10.3f %10.3f %10.3f %9d\n", (long long)s, r.seconds, fps,
                    fps / alone, median(r.frameMs), bench::percentile(r.frameMs, 0.99), median(r.traceMs), r.notFinal);
    }
    if (backend == "cuda")
        std::printf("\ndevice memory used by the renderer and its sessions: %.0f MB (brick budget %.0f MB)\n",
                    double(deviceUsedBytes() - deviceBefore) / 1e6, double(poolBytes) / 1e6);
    return 0;
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("session_bench", argc, argv, run); }
