// JPEG encoding as the server does it (issue 10): the time libjpeg-turbo takes for one frame at
// 800x600 and 1920x1080, quality 50/80/95, from RGBA (encodeJpeg: colour conversion and chroma
// subsampling inside the encoder) and from the YCbCr 4:2:0 planes the renderer can write
// (encodeJpegFromYuv420: neither). The frame is a real render of a dataset, not a flat image,
// since the entropy coder's time depends on the content. Median of --reps encodes each.
//
//   jpeg_bench [--dataset DIR | --phantom phantom:ct:256x256x128] [--work DIR] [--reps 31]
//              [--tau 1] [--threads 0] [--distance 1]
//
// --distance scales the camera's distance (1: the default view, the whole volume in frame; 0.4:
// the volume fills the frame, the dearer case for the entropy coder).
#include <chrono>
#include <cstdio>
#include <filesystem>

#include "bench_stats.h"
#include "builder/octree_builder.h"
#include "core/args.h"
#include "core/tool_main.h"
#include "image/image.h"
#include "phantoms/phantom.h"
#include "render/renderer.h"
#include "store/brick_store.h"

using namespace svr;

namespace {

using Clock = std::chrono::steady_clock;

struct Frame {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba, planes; // planes: Y, then Cb, then Cr
};

// The same view rendered twice, into RGBA and into planes, as the render service would.
Frame renderFrame(Renderer& renderer, BrickStore& store, int width, int height, float tau,
                  float distance) {
    // defaultView's angles; distance < 1 brings the camera closer, so the volume fills more.
    View view = orbitView(store.volume(), 24.23f, 17.7f, distance);
    view.width = width;
    view.height = height;
    view.tolerance = tau;
    Frame f;
    f.width = width;
    f.height = height;
    f.rgba.assign(std::size_t(width) * height * 4, 0);
    f.planes.assign(lumaBytes(width, height) + 2 * chromaBytes(width, height), 0);
    auto context = renderer.makeContext();
    FrameOutput rgba;
    rgba.rgba = f.rgba.data();
    renderer.render(*context, store, view, {}, rgba);
    FrameOutput yuv;
    yuv.format = PixelFormat::Yuv420;
    yuv.planes[0] = f.planes.data();
    yuv.planes[1] = yuv.planes[0] + lumaBytes(width, height);
    yuv.planes[2] = yuv.planes[1] + chromaBytes(width, height);
    renderer.render(*context, store, view, {}, yuv);
    return f;
}

template <class Encode> double medianMs(int reps, std::size_t& bytes, Encode encode) {
    std::vector<double> times;
    for (int i = 0; i < reps; ++i) {
        const auto start = Clock::now();
        bytes = encode().size();
        times.push_back(std::chrono::duration<double, std::milli>(Clock::now() - start).count());
    }
    return bench::median(times);
}

int run(int argc, char** argv) {
    Args args(argc, argv);
    args.allowOnly({"dataset", "phantom", "work", "reps", "tau", "threads", "distance"});
    const int reps = int(args.integer("reps", 31));
    if (reps < 1 || reps > 100000) throw Error("--reps must be 1..100000");
    std::string dataset = args.str("dataset", "");
    std::string work;
    if (dataset.empty()) {
        const std::string spec = args.str("phantom", "phantom:ct:256x256x128");
        work =
            args.str("work", (std::filesystem::temp_directory_path() / "svr-jpeg-bench").string());
        std::filesystem::remove_all(work);
        BuildOptions build;
        build.showProgress = false;
        buildDataset(*createPhantomFromSpec(spec), work, build);
        dataset = work;
        std::printf("dataset: %s (built into %s)\n", spec.c_str(), work.c_str());
    } else {
        std::printf("dataset: %s\n", dataset.c_str());
    }
    auto store = BrickStore::open(dataset);
    auto renderer = makeRenderer("cpu", unsigned(args.integer("threads", 0)));
    const float tau = float(args.number("tau", 1.0));
    const float distance = float(args.number("distance", 1.0));
    if (!(distance > 0.05f && distance < 100.f)) throw Error("--distance must be in (0.05, 100)");
    std::printf(
        "median of %d encodes, one thread, libjpeg-turbo; planes/RGBA < 1: planes faster\n\n",
        reps);
    std::printf("| size | quality | bytes | from RGBA ms | from planes ms | planes/RGBA |\n");
    std::printf("| --- | ---: | ---: | ---: | ---: | ---: |\n");
    for (auto [w, h] : {std::pair<int, int>{800, 600}, {1920, 1080}}) {
        const Frame f = renderFrame(*renderer, *store, w, h, tau, distance);
        std::size_t covered = 0; // pixels that are not the black background
        for (std::size_t i = 0; i < f.rgba.size(); i += 4)
            covered += (f.rgba[i] | f.rgba[i + 1] | f.rgba[i + 2]) != 0;
        std::fprintf(stderr, "%dx%d: %.1f %% of the pixels not background\n", w, h,
                     100.0 * double(covered) / double(std::size_t(w) * h));
        const std::uint8_t* planes[3] = {f.planes.data(), f.planes.data() + lumaBytes(w, h),
                                         f.planes.data() + lumaBytes(w, h) + chromaBytes(w, h)};
        for (int q : {50, 80, 95}) {
            std::size_t rgbaBytes = 0, planeBytes = 0;
            const double rgbaMs =
                medianMs(reps, rgbaBytes, [&] { return encodeJpeg(f.rgba.data(), w, h, q); });
            const double planeMs =
                medianMs(reps, planeBytes, [&] { return encodeJpegFromYuv420(planes, w, h, q); });
            std::printf("| %dx%d | %d | %zu / %zu | %.2f | %.2f | %.2f |\n", w, h, q, rgbaBytes,
                        planeBytes, rgbaMs, planeMs, planeMs / rgbaMs);
        }
    }
    store.reset();
    if (!work.empty()) std::filesystem::remove_all(work);
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    return runTool("jpeg_bench", argc, argv, run);
}
