// GPU rendering benchmark (issue 4): the CUDA backend on a dataset built from a phantom, all
// three methods at tau 1..16, random orbit views, against the dense 3-D texture baseline in the
// same run; then a cold start to the final frame and a pool smaller than the dataset.
//
//   gpu_render_bench [--phantom phantom:ct:512x512x400] [--work DIR] [--size 1920x1080]
//                    [--views 8] [--repeats 15] [--pool-mb 4096] [--small-pool-mb 128]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include "bench_stats.h"
#include "core/tool_main.h"
#include "builder/octree_builder.h"
#include "core/args.h"
#include "core/error.h"
#include "cuda/cuda_renderer.h"
#include "cuda/device_check.h"
#include "dense_baseline.h"
#include "phantoms/phantom.h"
#include "render/cut.h"
#include "render/renderer.h"
#include "store/brick_store.h"

using namespace svr;

using svr::bench::median;

namespace {

// Drops the OS page cache of a dataset's files, so the next open reads from the disk.
void dropPageCache(const std::string& dir) {
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        int fd = ::open(entry.path().c_str(), O_RDONLY);
        if (fd < 0) continue;
        ::fdatasync(fd);
        ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
        ::close(fd);
    }
}


int run(int argc, char** argv) {
    Args args(argc, argv);
    const std::string spec = args.str("phantom", "phantom:ct:512x512x400");
    const std::string work = args.str("work", "/tmp/svr-gpu-bench");
    auto size = parseIntList(args.str("size", "1920x1080"), 2, "--size");
    const int viewCount = int(args.integer("views", 8));
    const int repeats = int(args.integer("repeats", 15));
    if (cuda::deviceCount() == 0) throw Error("gpu_render_bench needs a CUDA device");
    std::printf("device: %s\n", cuda::describeDevice().c_str());

    // The dataset and the dense volume from the same phantom.
    std::filesystem::create_directories(work);
    const std::string dir = work + "/dataset";
    PhantomPtr phantom = createPhantomFromSpec(spec);
    if (!std::filesystem::exists(dir)) {
        BuildOptions options;
        options.showProgress = false;
        BuildReport r = buildDataset(*phantom, dir, options);
        std::printf("built %s in %.1f s\n", spec.c_str(), r.seconds);
    }
    auto store = BrickStore::open(dir);
    const VolumeInfo& volume = store->volume();
    if (volume.storedBits != 8) throw Error("the dense baseline takes 8-bit data");
    std::vector<std::uint16_t> slices(std::size_t(volume.voxelCount()));
    phantom->rewind();
    phantom->readSlices(0, volume.dims[2], slices.data());
    std::vector<std::uint8_t> dense(slices.begin(), slices.end());
    slices = {};
    bench::DenseBaseline baseline(dense, volume);

    cuda::CudaRendererOptions options;
    options.poolBytes = std::uint64_t(args.integer("pool-mb", 4096)) << 20;
    auto gpu = cuda::makeCudaRenderer(options);
    std::vector<View> views = bench::randomOrbitViews(volume, viewCount, int(size[0]), int(size[1]));

    // Dense baseline.
    ValueRange range = storedValueRange(*store, Method::Linear);
    TransferFunction tf(views[0].transferFunction, volume, range.lo, range.hi);
    double denseShaded = 0, denseFlat = 0;
    {
        std::vector<double> shaded, flat;
        for (const View& v : views) {
            baseline.render(v, tf, true);
            for (int r = 0; r < repeats; ++r) shaded.push_back(baseline.render(v, tf, true));
            for (int r = 0; r < repeats; ++r) flat.push_back(baseline.render(v, tf, false));
        }
        denseShaded = median(shaded);
        denseFlat = median(flat);
    }

    std::printf("\n%dx%d, %d random orbit views x %d repeats, median; kernel = CUDA events around the "
                "ray-casting kernel, frame = whole render() call (cut on the CPU, image download)\n",
                int(size[0]), int(size[1]), viewCount, repeats);
    std::printf("%-8s %5s %10s %10s %12s %12s %8s %10s %10s\n", "method", "tau", "kernel ms", "frame ms",
                "/dense shd", "/dense flat", "bricks", "cut MB", "final");
    std::printf("%-8s %5s %10.3f %10s %12s %12s\n", "dense", "-", denseShaded, "-", "1.00 (shaded)", "");
    std::printf("%-8s %5s %10.3f %10s %12s %12s\n", "dense", "-", denseFlat, "-", "", "1.00 (flat)");
    for (Method method : {Method::Split, Method::Nearest, Method::Linear}) {
        for (float tau : {1.f, 2.f, 4.f, 8.f, 16.f}) {
            std::vector<double> kernel, frame, bricks, bytes;
            bool allFinal = true;
            for (View v : views) {
                v.method = method;
                v.tolerance = tau;
                gpu->render(*store, v); // warm: bricks resident, buffers sized
                for (int r = 0; r < repeats; ++r) {
                    RenderResult res = gpu->render(*store, v);
                    kernel.push_back(res.stats.traceMs);
                    frame.push_back(res.stats.timeMs);
                    bricks.push_back(double(res.stats.bricksUsed));
                    bytes.push_back(double(res.stats.cutBytes));
                    allFinal = allFinal && res.stats.final;
                }
            }
            double k = median(kernel);
            std::printf("%-8s %5.0f %10.3f %10.3f %12.2f %12.2f %8.0f %10.1f %10s\n", toString(method), tau, k,
                        median(frame), k / denseShaded, k / denseFlat, median(bricks), median(bytes) / 1e6,
                        allFinal ? "yes" : "NO");
        }
    }

    // Cold start: an empty pool to the final frame, waiting, and interactively (the host's
    // brick cache and the OS page cache warm); then truly cold: a store opened anew after the
    // OS page cache of its files was dropped, and an empty pool.
    std::printf("\ncold start, view 0, split:\n%-40s %10s %10s %12s\n", "", "tau", "ms", "MB uploaded");
    for (float tau : {1.f, 8.f}) {
        View v = views[0];
        v.tolerance = tau;
        {
            dropPageCache(dir);
            auto t0 = std::chrono::steady_clock::now();
            auto coldStore = BrickStore::open(dir);
            auto fresh = cuda::makeCudaRenderer(options);
            RenderResult r = fresh->render(*coldStore, v);
            double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            std::printf("%-40s %10.0f %10.1f %12.1f\n", "truly cold: open + waiting render -> final", tau, ms,
                        double(r.stats.bytesUploaded) / 1e6);
            fresh->forget(*coldStore);
        }
        {
            auto fresh = cuda::makeCudaRenderer(options);
            auto t0 = std::chrono::steady_clock::now();
            RenderResult r = fresh->render(*store, v);
            double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            std::printf("%-40s %10.0f %10.1f %12.1f\n", "empty pool: waiting render -> final", tau, ms, double(r.stats.bytesUploaded) / 1e6);
        }
        {
            auto fresh = cuda::makeCudaRenderer(options);
            RenderOptions interactive;
            interactive.waitForBricks = false;
            auto t0 = std::chrono::steady_clock::now();
            std::uint64_t uploaded = 0;
            int frames = 0;
            RenderResult r;
            do {
                r = fresh->render(*store, v, interactive);
                uploaded += r.stats.bytesUploaded;
                ++frames;
            } while (!r.stats.final && frames < 100000);
            double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            char label[64];
            std::snprintf(label, sizeof label, "empty pool: interactive, %d frames", frames);
            std::printf("%-40s %10.0f %10.1f %12.1f\n", label, tau, ms, double(uploaded) / 1e6);
        }
    }

    // A pool far smaller than the dataset: each tau over the orbit, waiting for bricks.
    cuda::CudaRendererOptions small = options;
    small.poolBytes = std::uint64_t(args.integer("small-pool-mb", 128)) << 20;
    // Measured: every split brick of the dataset decoded, as the pool would hold it (a uniform
    // brick fills its slot too).
    std::uint64_t datasetBytes = 0, splitBricks = 0;
    const LevelGeometry& g = store->geometry();
    for (int level = 0; level < g.levelCount; ++level)
        for (std::int64_t z = 0; z < g.bricks[level][2]; ++z)
            for (std::int64_t y = 0; y < g.bricks[level][1]; ++y)
                for (std::int64_t x = 0; x < g.bricks[level][0]; ++x) {
                    BrickKey key{Method::Split, std::uint8_t(level), std::uint32_t(x), std::uint32_t(y), std::uint32_t(z)};
                    if (!store->node(key).exists()) continue;
                    BrickPtr b = store->brick(key);
                    datasetBytes += b->uniform ? b->voxelCount() * sizeof(SplitVoxel) : b->payloadBytes();
                    ++splitBricks;
                }
    std::printf("\nbrick budget %llu MB (split share 60 %%), dataset: %llu split bricks, %.0f MB decoded (measured):\n"
                "%5s %12s %12s %14s\n",
                (unsigned long long)(small.poolBytes >> 20), (unsigned long long)splitBricks,
                double(datasetBytes) / 1e6, "tau", "final views",
                "median ms", "MB up / view");
    for (float tau : {1.f, 4.f, 8.f}) {
        auto renderer = cuda::makeCudaRenderer(small);
        int finals = 0;
        std::vector<double> ms;
        double uploaded = 0;
        for (View v : views) {
            v.tolerance = tau;
            RenderResult r = renderer->render(*store, v);
            finals += r.stats.final;
            ms.push_back(r.stats.timeMs);
            uploaded += double(r.stats.bytesUploaded);
        }
        std::printf("%5.0f %9d/%-2d %12.1f %14.1f\n", tau, finals, int(views.size()), median(ms),
                    uploaded / 1e6 / double(views.size()));
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) { return svr::runTool("gpu_render_bench", argc, argv, run); }
