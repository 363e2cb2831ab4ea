// render_bench: CPU backend frame time at 800x600 for split, nearest and linear at
// tau = 1, 2, 4, 8, 16, median over orbit views after a warm-up. Builds an in-memory CT-like
// volume (air, soft tissue, a bone shell, noise), or opens a dataset given as the argument.
// With --view the one view of that file (its size unless --width/--height) replaces the orbit;
// --cases picks the method:tau pairs (default every method at every tau); --no-uniform-normals
// (a dataset only) serves split bricks as stored, unlit uniform voxels; --no-nearest-apron
// (a dataset only) serves nearest bricks as stored, without the neighbours' apron (their
// gradients clamped at brick borders); --linear-jitter off samples linear at the middles of its
// steps; --split-edge W draws split planes as edge bands W level-0 voxels wide
// (RenderOptions::splitEdgeWidth). first_ms is each view's first frame, from a store opened for it (its cache empty, the
// files in the OS page cache): the cost of fetching and decoding the view's bricks.
//
//   render_bench [DATASET_DIR] [--size N] [--repeats R] [--threads T] [--width W] [--height H]
//                [--view VIEW.json] [--cases split:1,linear:1,...] [--no-uniform-normals]
//                [--no-nearest-apron] [--linear-jitter on|off] [--split-edge W]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>

#include "bench_stats.h"
#include "core/tool_main.h"
#include "core/args.h"
#include "core/error.h"
#include "memory_provider.h"
#include "render/cpu_renderer.h"
#include "render/presets.h"
#include "render/view_json.h"
#if defined(SVR_BENCH_WITH_STORE)
#include "store/brick_store.h"
#endif

using svr::bench::median;

namespace {

using namespace svr;

std::unique_ptr<test::MemoryProvider> ctPhantom(int n) {
    test::MemoryVolume v;
    v.info.dims = {n, n, n * 3 / 4};
    v.info.spacing = {0.9, 0.9, 1.2};
    v.info.storedBits = 16;
    v.info.mapping.intercept = -32768;
    v.info.mapping.unit = "HU";
    v.brickEdge = 32;
    Vec3 c(float(n) * 0.5f, float(n) * 0.5f, float(n) * 0.375f);
    v.value = [c, n](int i, int j, int k) {
        Vec3 p = (Vec3(float(i), float(j), float(k)) - c) / (float(n) * 0.5f);
        p.z *= 1.3f;
        float r = length(p);
        std::uint32_t h = std::uint32_t(i) * 73856093u ^ std::uint32_t(j) * 19349663u ^
                          std::uint32_t(k) * 83492791u;
        float noise = float((h >> 8) % 41) - 20.f;
        float hu = r > 0.9f ? -1000.f : (r > 0.8f ? 40.f : (r > 0.7f ? 900.f : 30.f));
        return std::uint16_t(std::lround(hu + noise + 32768.f));
    };
    return std::make_unique<test::MemoryProvider>(v);
}

View orbit(const VolumeInfo& info, int index, int count, int w, int h) {
    View v = defaultView(info);
    Vec3 centre = v.camera.focalPoint;
    float distance = length(v.camera.position - centre);
    float angle = 2.f * float(M_PI) * float(index) / float(count);
    v.camera.position = centre + Vec3(std::cos(angle), std::sin(angle), 0.35f) * (distance * 0.95f);
    v.width = w;
    v.height = h;
    return v;
}

int run(int argc, char** argv) {
    Args args(argc, argv, {"no-uniform-normals", "no-nearest-apron"});
    args.allowOnly({"size", "repeats", "threads", "width", "height", "view", "cases",
                    "no-uniform-normals", "no-nearest-apron", "linear-jitter", "split-edge"});
    int n = int(args.integer("size", 256));
    int repeats = int(args.integer("repeats", 3));
    int w = int(args.integer("width", 800)), h = int(args.integer("height", 600));
    std::shared_ptr<BrickProvider> provider;
    std::function<std::shared_ptr<BrickProvider>()> reopen; // a fresh store: an empty cache
    std::string name;
    if (!args.positionals().empty()) {
#if defined(SVR_BENCH_WITH_STORE)
        StoreOptions options;
        options.shadingNormals = !args.flag("no-uniform-normals"); // the before of that change
        options.nearestApron = !args.flag("no-nearest-apron");     // likewise
        const std::string dir = args.positionals()[0];
        reopen = [dir, options] { return std::shared_ptr<BrickProvider>(BrickStore::open(dir, options)); };
        provider = reopen();
        name = dir;
#else
        throw Error("this build has no store: run without a dataset");
#endif
    } else {
        auto start = std::chrono::steady_clock::now();
        provider = ctPhantom(n);
        name = "in-memory CT phantom " + std::to_string(n) + "x" + std::to_string(n) + "x" +
               std::to_string(n * 3 / 4) + " (16-bit, spacing 0.9x0.9x1.2)";
        std::printf("# built %s in %.1f s\n", name.c_str(),
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    }
    std::vector<View> views;
    if (args.has("view")) {
        std::ifstream in(args.required("view"));
        if (!in) throw Error("cannot read " + args.required("view"));
        std::stringstream text;
        text << in.rdbuf();
        View v = parseViewText(text.str(), defaultView(provider->volume()), args.required("view"));
        if (args.has("width")) v.width = w;
        if (args.has("height")) v.height = h;
        w = v.width;
        h = v.height;
        views.push_back(v);
    } else {
        for (int vi = 0; vi < 4; ++vi) views.push_back(orbit(provider->volume(), vi, 4, w, h));
    }
    std::vector<std::pair<Method, float>> cases;
    if (args.has("cases")) {
        std::stringstream list(args.required("cases"));
        for (std::string item; std::getline(list, item, ',');) {
            auto colon = item.find(':');
            if (colon == std::string::npos) throw Error("--cases wants method:tau items, got '" + item + "'");
            char* end = nullptr;
            const std::string tauText = item.substr(colon + 1);
            const float tau = std::strtof(tauText.c_str(), &end);
            if (tauText.empty() || *end != '\0' || !(tau >= 0.f))
                throw Error("--cases: '" + item + "' needs a tolerance >= 0 after the colon");
            cases.emplace_back(parseMethod(item.substr(0, colon).c_str()), tau);
        }
    } else {
        for (Method m : {Method::Split, Method::Nearest, Method::Linear})
            for (float tau : {1.f, 2.f, 4.f, 8.f, 16.f}) cases.emplace_back(m, tau);
    }
    CpuRenderer renderer(unsigned(args.integer("threads", 0)));
    RenderOptions options;
    options.linearJitter = args.onOff("linear-jitter", options.linearJitter);
    options.splitEdgeWidth = float(args.number("split-edge", options.splitEdgeWidth));
    std::printf("# %s, %dx%d, CPU backend, %d %s x %d repeats, median\n", name.c_str(), w, h,
                int(views.size()), args.has("view") ? "view" : "orbit views", repeats);
    std::printf("%-8s %5s %9s %9s %8s %9s %9s %9s\n", "method", "tau", "ms", "trace_ms", "bricks",
                "cut_nodes", "cut_MB", reopen ? "first_ms" : "");
    for (auto [m, tau] : cases) {
        std::vector<double> times, traces, firsts;
        double bricks = 0, nodes = 0, bytes = 0;
        for (View v : views) {
            v.method = m;
            v.tolerance = tau;
            if (reopen) provider = reopen();
            // warm-up: bricks fetched, caches warm
            firsts.push_back(renderer.render(*provider, v, options).stats.timeMs);
            for (int r = 0; r < repeats; ++r) {
                RenderResult res = renderer.render(*provider, v, options);
                times.push_back(res.stats.timeMs);
                traces.push_back(res.stats.traceMs);
                bricks += double(res.stats.bricksUsed);
                nodes += double(res.stats.cutNodes);
                bytes += double(res.stats.cutBytes);
            }
        }
        double k = double(times.size());
        std::printf("%-8s %5g %9.1f %9.1f %8.0f %9.0f %9.2f", toString(m), double(tau),
                    median(times), median(traces), bricks / k, nodes / k, bytes / k / 1e6);
        if (reopen) std::printf(" %9.1f", median(firsts));
        std::printf("\n");
        std::fflush(stdout);
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("render_bench", argc, argv, run); }
