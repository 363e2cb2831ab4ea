// svr-bench (SPEC §9): speed against accuracy of split, nearest and linear on one dataset.
// For a fixed set of views (8 orbit views at two distances, 2 extreme close-ups), every method
// and tau, it measures frame time (median of repeats after a warm-up), the cut's bricks and
// bytes, and the error against a reference image rendered from level 0 (trilinear at
// quarter-voxel steps without jitter for scalars, nearest for labels): PSNR, SSIM, mean CIEDE2000, silhouette error and false-colour fraction
// (tests/bench/eval, docs/EVALUATION.md). Also the working set against the view distance and
// against dataset size. Writes CSV; scripts/eval.sh turns it into charts.
//
//   svr-bench --name NAME --out DIR (--dataset DIR | --input FILE|phantom:... [--work DIR])
//             [--preset P | --tf FILE.json] [--backend cpu|cuda] [--size 800x600]
//             [--repeats 5] [--taus 1,2,4,8,16] [--methods split,nearest,linear]
//             [--views N] [--threads T] [--save-images DIR [--image-tau T]] [--distance-sweep]
//             [--linear-jitter on|off] [--linear-preintegration on|off] [--no-uniform-normals]
//             [--split-edge W]
// --save-images writes the first view's reference and each method's picture at --image-tau
// (one of --taus, 8 unless given), and them side by side.
//   svr-bench --scaling 256,512,1024 --out DIR --work DIR [--backend ...] [--size ...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench_stats.h"
#include "core/tool_main.h"
#include "builder/octree_builder.h"
#include "core/args.h"
#include "core/error.h"
#include "eval/false_colour.h"
#include "eval/image_metrics.h"
#include "eval/ray_census.h"
#include "image/image.h"
#include "phantoms/phantom.h"
#include "readers/open_volume.h"
#include "render/presets.h"
#include "render/renderer.h"
#include "render/view_json.h"
#include "store/brick_store.h"

namespace fs = std::filesystem;
using namespace svr;

using svr::bench::median;

namespace {

const char* const kUsage =
    "usage: svr-bench --name NAME --out DIR (--dataset DIR | --input FILE|phantom:SPEC "
    "[--work DIR])\n"
    "                 [--preset P | --tf FILE.json] [--backend cpu|cuda] [--size WxH]\n"
    "                 [--repeats N] [--taus 1,2,4,8,16] [--methods split,nearest,linear]\n"
    "                 [--views N] [--threads T] [--save-images DIR [--image-tau T]]\n"
    "                 [--distance-sweep]\n"
    "                 [--linear-jitter on|off] [--linear-preintegration on|off]\n"
    "                 [--no-uniform-normals] [--split-edge W]\n"
    "       svr-bench --scaling 256,512,1024 --out DIR --work DIR [--backend B] [--size WxH]\n";

struct NamedView {
    std::string name;
    View view;
};

// 8 orbit views (4 at the distance that frames the volume, 4 at twice it) and 2 close-ups
// (8x and 24x magnification: the field of view narrowed, aimed at the volume's centre).
std::vector<NamedView> benchViews(const VolumeInfo& volume, const TransferFunctionSpec& tf,
                                  int width, int height) {
    std::vector<NamedView> views;
    auto add = [&](const std::string& name, View v) {
        v.transferFunction = tf;
        v.width = width;
        v.height = height;
        views.push_back({name, v});
    };
    for (int i = 0; i < 4; ++i) {
        float az = 30.f + 90.f * float(i);
        add("near-az" + std::to_string(int(az)), orbitView(volume, az, 20.f, 1.f));
    }
    for (int i = 0; i < 4; ++i) {
        float az = 75.f + 90.f * float(i);
        add("far-az" + std::to_string(int(az)), orbitView(volume, az, -15.f, 2.f));
    }
    for (float zoom : {8.f, 24.f}) {
        View v = orbitView(volume, zoom == 8.f ? 30.f : 210.f, zoom == 8.f ? 20.f : 5.f, 1.f);
        v.camera.viewAngle = 30.f / zoom;
        add("closeup-x" + std::to_string(int(zoom)), v);
    }
    return views;
}

std::vector<double> parseList(const std::string& text, const std::string& what) {
    std::vector<double> out;
    std::stringstream ss(text);
    std::string item;
    while (std::getline(ss, item, ','))
        if (!item.empty()) out.push_back(parseNumber(item, what));
    if (out.empty()) throw Error(what + ": empty list");
    return out;
}

Method parseMethod(const std::string& s) {
    if (s == "split") return Method::Split;
    if (s == "nearest") return Method::Nearest;
    if (s == "linear") return Method::Linear;
    throw Error("--methods: unknown method '" + s + "' (split, nearest, linear)");
}

std::string histogramText(const std::vector<std::int64_t>& h) {
    std::string s;
    for (std::size_t i = 0; i < h.size(); ++i) s += (i ? ";" : "") + std::to_string(h[i]);
    return s;
}

std::string fmt(double v, int digits = 4) {
    if (!std::isfinite(v)) return "nan";
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

// Opens or builds the dataset. Building goes into WORK/NAME (kept for later runs).
std::shared_ptr<BrickStore> openDataset(const Args& args, const std::string& name) {
    StoreOptions storeOptions;
    // --no-uniform-normals: uniform split voxels unlit, as before store/uniform_normals.h.
    storeOptions.shadingNormals = !args.flag("no-uniform-normals");
    if (args.has("dataset")) return BrickStore::open(args.required("dataset"), storeOptions);
    const std::string input = args.required("input");
    const std::string dir = args.str("work", "/tmp/svr-bench") + "/" + name;
    if (!fs::exists(dir)) {
        fs::create_directories(fs::path(dir).parent_path());
        VolumeSourcePtr source = isPhantomSpec(input) ? makePhantomFromSpec(input)
                                                      : openVolume(input, openOptionsFromArgs(args));
        BuildOptions options;
        options.showProgress = false;
        options.sourceName = input;
        BuildReport r = buildDataset(*source, dir, options);
        std::fprintf(stderr, "svr-bench: built %s from %s in %.1f s\n", dir.c_str(), input.c_str(),
                     r.seconds);
    }
    return BrickStore::open(dir, storeOptions);
}

TransferFunctionSpec chooseTransferFunction(const Args& args, const VolumeInfo& volume) {
    if (args.has("tf")) {
        const std::string path = args.required("tf");
        std::ifstream in(path);
        if (!in) throw fileError(path, "cannot open the transfer function file");
        std::stringstream ss;
        ss << in.rdbuf();
        nlohmann::json j;
        try {
            j = nlohmann::json::parse(ss.str());
        } catch (const nlohmann::json::exception& e) {
            throw fileError(path, std::string("not valid JSON: ") + e.what());
        }
        return parseTransferFunction(j, path);
    }
    if (args.has("preset")) return presetTransferFunction(args.required("preset"));
    return orbitView(volume, 0.f, 0.f, 1.f).transferFunction;
}

struct Measured {
    RenderResult image;       // the warm-up frame, with the float image
    double kernelMs = 0, frameMs = 0;
    RenderStats stats;
};

// One warm-up render (kept for its image), then `repeats` timed renders.
// The options every frame of the run takes (--linear-jitter); the reference adds its own.
RenderOptions gRunOptions;
bool gPreintegration = false; // --linear-preintegration: the views' preintegration, not the reference's

Measured measure(Renderer& renderer, BrickProvider& provider, const View& view, int repeats,
                 bool reference = false) {
    Measured m;
    RenderOptions plain = gRunOptions;
    if (reference) {
        plain.skipEmpty = false;       // it must not depend on node ranges
        plain.linearStepScale = 0.5f;  // a quarter voxel: finer than linear's own half voxel
        plain.linearJitter = false;
    }
    RenderOptions withFloat = plain;
    withFloat.floatImage = true;
    m.image = renderer.render(provider, view, withFloat);
    std::vector<double> kernel, frame;
    for (int r = 0; r < repeats; ++r) {
        RenderResult res = renderer.render(provider, view, plain);
        kernel.push_back(res.stats.traceMs);
        frame.push_back(res.stats.timeMs);
        m.stats = res.stats;
    }
    if (repeats <= 0) {
        kernel.push_back(m.image.stats.traceMs);
        frame.push_back(m.image.stats.timeMs);
        m.stats = m.image.stats;
    }
    m.kernelMs = median(kernel);
    m.frameMs = median(frame);
    return m;
}

class CsvFile {
public:
    CsvFile(const std::string& path, const std::vector<std::string>& columns)
        : mPath(path), mOut(path) {
        if (!mOut) throw fileError(path, "cannot write");
        row(columns);
    }
    void row(const std::vector<std::string>& cells) {
        for (std::size_t i = 0; i < cells.size(); ++i) mOut << (i ? "," : "") << cells[i];
        mOut << "\n";
        mOut.flush();
        if (!mOut) throw fileError(mPath, "write failed");
    }

private:
    std::string mPath;
    std::ofstream mOut;
};

const std::vector<std::string> kColumns = {
    "dataset", "preset", "method", "tau", "view", "size", "backend", "kernel_ms", "frame_ms",
    "time_ms", "bricks", "cut_bytes", "dataset_bricks", "psnr", "ssim", "ciede2000",
    "silhouette_error", "false_colour", "footprint", "final", "levels"};

// Side by side: panels left to right with a 4-pixel grey gap.
void writeComposite(const std::string& path, const std::vector<const RenderImage*>& panels) {
    const int gap = 4;
    int w = 0, h = 0;
    for (const RenderImage* p : panels) {
        w += p->width + (w ? gap : 0);
        h = std::max(h, p->height);
    }
    std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4, 96);
    int x0 = 0;
    for (const RenderImage* p : panels) {
        for (int y = 0; y < p->height; ++y)
            std::copy_n(&p->rgba[std::size_t(y) * p->width * 4], std::size_t(p->width) * 4,
                        &rgba[(std::size_t(y) * w + x0) * 4]);
        x0 += p->width + gap;
    }
    for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
    writePng(path, rgba.data(), w, h);
}

int radiusFor(float tau) { return std::max(1, int(std::ceil(tau))); }

std::uint64_t datasetBricks(const BrickStore& store) {
    std::uint64_t n = 0;
    for (const LevelSummary& l : store.metadata().levels) n += std::uint64_t(l.bricks);
    return n;
}

int runEvaluation(const Args& args) {
    const std::string name = args.required("name");
    const std::string out = args.required("out");
    fs::create_directories(out);
    auto opened = openDataset(args, name);
    const BrickStore& dataset = *opened;
    std::shared_ptr<BrickProvider> store = opened;
    const VolumeInfo& volume = store->volume();
    const bool labels = volume.kind == VolumeKind::Label;
    TransferFunctionSpec tf = chooseTransferFunction(args, volume);
    const std::string presetName = args.has("tf") ? fs::path(args.required("tf")).stem().string()
                                                  : (tf.preset.empty() ? "custom" : tf.preset);
    auto size = parseIntList(args.str("size", "800x600"), 2, "--size");
    const int width = int(size[0]), height = int(size[1]);
    const int repeats = int(args.integer("repeats", 5));
    const std::string backend = args.str("backend", "cpu");
    std::vector<double> taus = parseList(args.str("taus", "1,2,4,8,16"), "--taus");
    std::vector<Method> methods;
    {
        std::stringstream ss(args.str("methods", "split,nearest,linear"));
        std::string m;
        while (std::getline(ss, m, ',')) methods.push_back(parseMethod(m));
    }
    auto renderer = makeRenderer(backend, unsigned(args.integer("threads", 0)));
    std::vector<NamedView> views = benchViews(volume, tf, width, height);
    if (args.has("views")) views.resize(std::min<std::size_t>(views.size(), std::size_t(args.integer("views", 10))));
    const Method refMethod = labels ? Method::Nearest : Method::Linear;
    const std::string sizeText = std::to_string(width) + "x" + std::to_string(height);
    const std::string totalBricks = std::to_string(datasetBricks(dataset));
    std::fprintf(stderr, "svr-bench: %s (%s, %s), %zu views, %s, backend %s, reference %s at level 0%s,"
                         " linear jitter %s, pre-integration %s, uniform normals %s, split edge %g\n",
                 name.c_str(), labels ? "labels" : "scalar", presetName.c_str(), views.size(),
                 sizeText.c_str(), renderer->name(), toString(refMethod),
                 labels ? "" : " (quarter-voxel steps)", gRunOptions.linearJitter ? "on" : "off",
                 gPreintegration ? "on" : "off",
                 args.flag("no-uniform-normals") ? "off" : "on", double(gRunOptions.splitEdgeWidth));

    CsvFile csv(out + "/" + name + ".csv", kColumns);
    // Summary rows keyed by (method, tau): the per-view values, medians taken at the end.
    std::map<std::pair<int, double>, std::vector<std::vector<double>>> summary;
    const std::optional<std::string> imagesDir = args.optionalStr("save-images");
    const double imageTau = args.number("image-tau", 8.0);
    if (imagesDir && std::find(taus.begin(), taus.end(), imageTau) == taus.end())
        throw Error("--save-images takes its pictures at --image-tau (8 unless given), which must be one of --taus");
    if (!imagesDir && args.has("image-tau")) throw Error("--image-tau picks the pictures of --save-images: give it too");
    if (imagesDir) fs::create_directories(*imagesDir);
    std::ostringstream tauName;
    tauName << "tau" << imageTau; // tau8, tau16, tau0.5

    for (std::size_t vi = 0; vi < views.size(); ++vi) {
        const NamedView& nv = views[vi];
        auto t0 = std::chrono::steady_clock::now();
        View refView = nv.view;
        refView.method = refMethod;
        refView.tolerance = 0.f;
        Measured ref = measure(*renderer, *store, refView, std::min(repeats, 1), true);
        const RenderImage& R = ref.image.image;
        eval::RayCensus census = eval::RayCensus::take(*store, nv.view);
        std::map<int, eval::CensusCones> conesByRadius;
        auto conesFor = [&](int r) -> const eval::CensusCones& {
            auto it = conesByRadius.find(r);
            if (it == conesByRadius.end()) it = conesByRadius.emplace(r, census.cones(r)).first;
            return it->second;
        };
        auto metrics = [&](const RenderImage& T, float tau) {
            std::int64_t footprint = 0;
            std::vector<double> m(6);
            m[0] = eval::psnr(T.rgba.data(), R.rgba.data(), width, height);
            m[1] = eval::ssim(T.rgba.data(), R.rgba.data(), width, height);
            m[2] = eval::meanCiede2000(T.rgba.data(), R.rgba.data(), T.rgbaF.data(), R.rgbaF.data(),
                                       width, height, &footprint);
            m[3] = eval::silhouetteError(T.rgbaF.data(), R.rgbaF.data(), width, height);
            const eval::CensusCones& cones = conesFor(radiusFor(tau));
            m[4] = eval::falseColour(T.rgbaF.data(), width, height, cones.coneOfPixel, cones.cones)
                       .fraction;
            m[5] = double(footprint);
            return m;
        };
        auto emit = [&](const char* method, double tau, const Measured& r,
                        const std::vector<double>& m) {
            const double timeMs = backend == "cuda" ? r.kernelMs : r.frameMs;
            csv.row({name, presetName, method, fmt(tau, 2), nv.name, sizeText, renderer->name(),
                     fmt(r.kernelMs, 3), fmt(r.frameMs, 3), fmt(timeMs, 3),
                     std::to_string(r.stats.bricksUsed), std::to_string(r.stats.cutBytes),
                     totalBricks, fmt(m[0], 3), fmt(m[1], 5), fmt(m[2], 4), fmt(m[3], 5),
                     fmt(m[4], 5), fmt(m[5], 0), r.stats.final ? "1" : "0",
                     histogramText(r.stats.levelHistogram)});
        };
        {
            std::vector<double> m = metrics(R, 0.f);
            emit("reference", 0.0, ref, m);
        }
        std::map<int, RenderResult> atImageTau;
        for (Method method : methods)
            for (double tau : taus) {
                View v = nv.view;
                v.method = method;
                v.tolerance = float(tau);
                v.preintegration = gPreintegration;
                Measured r = measure(*renderer, *store, v, repeats);
                std::vector<double> m = metrics(r.image.image, float(tau));
                emit(toString(method), tau, r, m);
                const double timeMs = backend == "cuda" ? r.kernelMs : r.frameMs;
                summary[{int(method), tau}].push_back(
                    {r.kernelMs, r.frameMs, timeMs, double(r.stats.bricksUsed),
                     double(r.stats.cutBytes), m[0], m[1], m[2], m[3], m[4]});
                if (imagesDir && vi == 0 && tau == imageTau) atImageTau[int(method)] = r.image;
            }
        if (imagesDir && vi == 0) {
            std::vector<const RenderImage*> panels{&R};
            writePng(*imagesDir + "/" + name + "-reference.png", R.rgba.data(), width, height);
            for (Method method : {Method::Split, Method::Nearest, Method::Linear}) {
                auto it = atImageTau.find(int(method));
                if (it == atImageTau.end()) continue;
                const RenderImage& img = it->second.image;
                writePng(*imagesDir + "/" + name + "-" + toString(method) + "-" + tauName.str() + ".png",
                         img.rgba.data(), width, height);
                panels.push_back(&img);
            }
            writeComposite(*imagesDir + "/" + name + "-side-by-side.png", panels);
        }
        std::fprintf(stderr, "svr-bench: %s view %zu/%zu (%s) done in %.1f s\n", name.c_str(), vi + 1,
                     views.size(), nv.name.c_str(),
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }

    CsvFile sum(out + "/" + name + "-summary.csv",
                {"dataset", "preset", "method", "tau", "size", "backend", "views", "kernel_ms",
                 "frame_ms", "time_ms", "bricks", "cut_bytes", "dataset_bricks", "psnr", "ssim",
                 "ciede2000", "silhouette_error", "false_colour"});
    for (Method method : methods)
        for (double tau : taus) {
            const auto& rows = summary[{int(method), tau}];
            std::vector<std::string> cells{name, presetName, toString(method), fmt(tau, 2),
                                           sizeText, renderer->name(), std::to_string(rows.size())};
            const int digits[] = {3, 3, 3, 0, 0, 3, 5, 4, 5, 5};
            for (std::size_t c = 0; c < 10; ++c) {
                std::vector<double> col;
                for (const auto& r : rows) col.push_back(r[c]);
                cells.push_back(fmt(median(col), digits[c]));
                if (c == 4) cells.push_back(totalBricks);
            }
            sum.row(cells);
        }

    if (args.flag("distance-sweep")) {
        CsvFile dist(out + "/" + name + "-distance.csv",
                     {"dataset", "method", "tau", "distance", "backend", "time_ms", "bricks",
                      "cut_bytes", "dataset_bricks"});
        for (double tau : {1.0, 8.0})
            for (Method method : methods)
                for (double d : {0.5, 0.75, 1.0, 1.5, 2.0, 3.0, 4.0}) {
                    View v = orbitView(volume, 30.f, 20.f, float(d));
                    v.transferFunction = tf;
                    v.width = width;
                    v.height = height;
                    v.method = method;
                    v.tolerance = float(tau);
                    Measured r = measure(*renderer, *store, v, std::min(repeats, 3));
                    dist.row({name, toString(method), fmt(tau, 2), fmt(d, 2), renderer->name(),
                              fmt(backend == "cuda" ? r.kernelMs : r.frameMs, 3),
                              std::to_string(r.stats.bricksUsed), std::to_string(r.stats.cutBytes),
                              totalBricks});
                }
    }
    return 0;
}

// Working set against dataset size: CT phantoms of N^3 built into --work, view near-az30.
int runScaling(const Args& args) {
    const std::string out = args.required("out");
    const std::string work = args.str("work", "/tmp/svr-bench");
    fs::create_directories(out);
    fs::create_directories(work);
    auto size = parseIntList(args.str("size", "800x600"), 2, "--size");
    const std::string backend = args.str("backend", "cpu");
    const int repeats = int(args.integer("repeats", 3));
    auto renderer = makeRenderer(backend, unsigned(args.integer("threads", 0)));
    CsvFile csv(out + "/scaling.csv",
                {"phantom", "voxels", "method", "tau", "backend", "time_ms", "bricks", "cut_bytes",
                 "dataset_bricks", "dataset_stored_bytes", "build_s"});
    for (double n : parseList(args.required("scaling"), "--scaling")) {
        const std::string spec = "phantom:ct:" + fmt(n, 0) + "x" + fmt(n, 0) + "x" + fmt(n, 0);
        const std::string dir = work + "/ct-" + fmt(n, 0);
        double buildSeconds = 0.0;
        if (!fs::exists(dir)) {
            VolumeSourcePtr source = makePhantomFromSpec(spec);
            BuildOptions options;
            options.showProgress = false;
            options.sourceName = spec;
            buildSeconds = buildDataset(*source, dir, options).seconds;
            std::fprintf(stderr, "svr-bench: built %s in %.1f s\n", spec.c_str(), buildSeconds);
        }
        auto store = BrickStore::open(dir);
        std::shared_ptr<BrickProvider> provider = store;
        std::uint64_t stored[kMethodCount] = {0, 0, 0};
        for (const LevelSummary& l : store->metadata().levels)
            for (int m = 0; m < kMethodCount; ++m) stored[m] += l.storedBytes[std::size_t(m)];
        for (Method method : {Method::Split, Method::Nearest, Method::Linear})
            for (double tau : {1.0, 2.0, 4.0, 8.0, 16.0}) {
                View v = orbitView(store->volume(), 30.f, 20.f, 1.f);
                v.width = int(size[0]);
                v.height = int(size[1]);
                v.method = method;
                v.tolerance = float(tau);
                Measured r = measure(*renderer, *provider, v, repeats);
                csv.row({spec, std::to_string(store->volume().voxelCount()), toString(method),
                         fmt(tau, 2), renderer->name(),
                         fmt(backend == "cuda" ? r.kernelMs : r.frameMs, 3),
                         std::to_string(r.stats.bricksUsed), std::to_string(r.stats.cutBytes),
                         std::to_string(datasetBricks(*store)),
                         std::to_string(stored[int(method)]), fmt(buildSeconds, 1)});
            }
        std::fprintf(stderr, "svr-bench: scaling %s done\n", spec.c_str());
    }
    return 0;
}

int run(int argc, char** argv) {
    Args args(argc, argv, {"help", "distance-sweep", "no-uniform-normals"});
    if (args.flag("help")) {
        std::cout << kUsage;
        return 0;
    }
    std::set<std::string> known = {"help", "name", "out", "dataset", "input", "work", "preset",
                                   "tf", "backend", "size", "repeats", "taus", "methods",
                                   "views", "threads", "save-images", "distance-sweep",
                                   "scaling", "no-uniform-normals", "linear-jitter",
                                   "linear-preintegration", "split-edge", "image-tau"};
    for (const std::string& o : openOptionNames()) known.insert(o);
    args.allowOnly(known);
    gRunOptions.linearJitter = args.onOff("linear-jitter", gRunOptions.linearJitter);
    gPreintegration = args.onOff("linear-preintegration", false);
    gRunOptions.splitEdgeWidth = float(args.number("split-edge", gRunOptions.splitEdgeWidth));
    if (args.has("scaling")) return runScaling(args);
    if (!args.has("dataset") && !args.has("input"))
        throw Error("give --dataset DIR or --input FILE|phantom:SPEC\n" + std::string(kUsage));
    return runEvaluation(args);
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("svr-bench", argc, argv, run); }
