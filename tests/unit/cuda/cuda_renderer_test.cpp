// The CUDA backend against the CPU backend on real datasets (built here from phantoms, and the
// sample CT when SVR_SAMPLE_CT names its .nhdr): the same picture within 2/255 for 99.9% of the
// pixels and never beyond 2/255 (every run has measured at most 1/255). And the pool: small pools draw ancestors, then converge.
#include <gtest/gtest.h>

#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <thread>

#include "builder/octree_builder.h"
#include "cuda/cuda_renderer.h"
#include "cuda/device_check.h"
#include "image/image.h"
#include "phantoms/phantom.h"
#include "readers/open_volume.h"
#include "render/renderer.h"
#include "store/brick_store.h"

namespace svr {

namespace {

namespace fs = std::filesystem;

struct Dataset {
    std::string name;
    std::shared_ptr<BrickStore> store;
};

fs::path scratch() {
    static fs::path dir = fs::path(::testing::TempDir()) / ("svr_cuda_" + std::to_string(getpid()));
    return dir;
}

std::shared_ptr<BrickStore> buildFrom(VolumeSource& source, const std::string& name) {
    fs::create_directories(scratch());
    std::string dir = (scratch() / name).string();
    fs::remove_all(dir);
    BuildOptions options;
    options.showProgress = false;
    buildDataset(source, dir, options);
    return BrickStore::open(dir);
}

std::vector<Dataset>& datasets() {
    static std::vector<Dataset> all = [] {
        std::vector<Dataset> d;
        for (const char* spec : {"phantom:ct:160x160x128", "phantom:labels:160x160x160", "phantom:sheets:128x128x128"}) {
            VolumeSourcePtr source = makePhantomFromSpec(spec);
            std::string name = std::string(spec).substr(8, std::string(spec).find(':', 8) - 8);
            d.push_back({name, buildFrom(*source, name)});
        }
        if (const char* ct = std::getenv("SVR_SAMPLE_CT")) {
            VolumeSourcePtr source = openVolume(ct);
            d.push_back({"cranium", buildFrom(*source, "cranium")});
        }
        return d;
    }();
    return all;
}

struct Agreement {
    std::int64_t pixels = 0, within2 = 0;
    int worst = 0;
    std::string where; // the worst pixel: its view, position and both colours

    void add(const Agreement& o) {
        pixels += o.pixels;
        within2 += o.within2;
        if (o.worst > worst) {
            worst = o.worst;
            where = o.where;
        }
    }
};

void compare(const RenderImage& a, const RenderImage& b, Agreement& out, const std::string& view = {}) {
    ASSERT_EQ(a.rgba.size(), b.rgba.size());
    for (std::size_t p = 0; p < a.rgba.size(); p += 4) {
        int d = 0;
        for (int c = 0; c < 4; ++c) d = std::max(d, std::abs(int(a.rgba[p + c]) - int(b.rgba[p + c])));
        out.within2 += d <= 2;
        if (d > out.worst) {
            auto rgba = [&](const RenderImage& i) {
                return std::to_string(i.rgba[p]) + "," + std::to_string(i.rgba[p + 1]) + "," +
                       std::to_string(i.rgba[p + 2]) + "," + std::to_string(i.rgba[p + 3]);
            };
            const std::size_t pixel = p / 4;
            out.where = view + " pixel (" + std::to_string(pixel % std::size_t(a.width)) + ", " +
                        std::to_string(pixel / std::size_t(a.width)) + "): cpu " + rgba(a) + ", cuda " + rgba(b);
        }
        out.worst = std::max(out.worst, d);
        ++out.pixels;
    }
}

// With SVR_AGREEMENT_IMAGES=DIR, both pictures of every view with a pixel beyond 2/255 are
// written there as PNG, to find out where and why the backends differ.
void keepDisagreement(const RenderImage& cpu, const RenderImage& gpu, const Agreement& a,
                      const std::string& name) {
    const char* dir = std::getenv("SVR_AGREEMENT_IMAGES");
    if (!dir || a.worst <= 2) return;
    fs::create_directories(dir);
    writePng((fs::path(dir) / (name + "-cpu.png")).string(), cpu.rgba.data(), cpu.width, cpu.height);
    writePng((fs::path(dir) / (name + "-cuda.png")).string(), gpu.rgba.data(), gpu.width, gpu.height);
}

bool haveGpu() { return cuda::deviceCount() > 0; }

} // namespace

TEST(CudaRenderer, AgreesWithTheCpuBackend) {
    if (!haveGpu()) GTEST_SKIP() << "no CUDA device on this machine";
    auto cpu = makeRenderer("cpu");
    auto gpu = makeRenderer("cuda");
    std::printf("%-8s %-8s %4s %10s %12s %6s\n", "dataset", "method", "tau", "pixels", "within 2/255", "worst");
    for (Dataset& ds : datasets()) {
        for (Method method : {Method::Split, Method::Nearest, Method::Linear}) {
            for (float tau : {1.f, 2.f, 8.f}) {
                Agreement agreement;
                for (float azimuth : {0.f, 110.f, 230.f}) {
                    View view = orbitView(ds.store->volume(), azimuth, 25.f, azimuth > 200.f ? 0.6f : 1.f);
                    view.method = method;
                    view.tolerance = tau;
                    view.width = 320;
                    view.height = 240;
                    RenderResult a = cpu->render(*ds.store, view);
                    RenderResult b = gpu->render(*ds.store, view);
                    ASSERT_TRUE(b.stats.final) << ds.name;
                    const std::string name = ds.name + "-" + toString(method) + "-tau" +
                                             std::to_string(int(tau)) + "-az" + std::to_string(int(azimuth));
                    Agreement one;
                    compare(a.image, b.image, one, name);
                    keepDisagreement(a.image, b.image, one, name);
                    agreement.add(one);
                }
                double fraction = double(agreement.within2) / double(agreement.pixels);
                std::printf("%-8s %-8s %4.0f %10lld %11.4f%% %6d\n", ds.name.c_str(), toString(method), tau,
                            (long long)agreement.pixels, 100.0 * fraction, agreement.worst);
                EXPECT_GE(fraction, 0.999) << ds.name << " " << toString(method) << " tau " << tau;
                EXPECT_LE(agreement.worst, 2) << ds.name << " " << toString(method) << " tau " << tau
                                              << ", worst at " << agreement.where;
            }
        }
    }
}

TEST(CudaRenderer, ColdSmallPoolDrawsAncestorsThenBecomesFinal) {
    if (!haveGpu()) GTEST_SKIP() << "no CUDA device on this machine";
    Dataset& ds = datasets()[0];
    cuda::CudaRendererOptions options;
    options.poolBytes = 64ull << 20;
    auto gpu = cuda::makeCudaRenderer(options);
    View view = orbitView(ds.store->volume(), 40.f, 20.f, 1.f);
    view.tolerance = 1.f;
    view.width = 320;
    view.height = 240;
    RenderOptions interactive;
    interactive.waitForBricks = false;
    RenderResult first = gpu->render(*ds.store, view, interactive);
    EXPECT_FALSE(first.stats.final);
    EXPECT_GT(first.stats.bricksMissing, 0);
    RenderResult last;
    int frames = 0;
    for (; frames < 400; ++frames) {
        last = gpu->render(*ds.store, view, interactive);
        if (last.stats.final) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ASSERT_TRUE(last.stats.final) << "not final after " << frames << " frames";
    RenderResult reference = makeRenderer("cpu")->render(*ds.store, view);
    Agreement agreement;
    compare(reference.image, last.image, agreement);
    EXPECT_GE(double(agreement.within2) / double(agreement.pixels), 0.999);
    EXPECT_LE(agreement.worst, 2);
    std::printf("cold start: final after %d interactive frames\n", frames + 1);
}

TEST(CudaRenderer, PoolSmallerThanTheWorkingSetStillDrawsTheWholeVolume) {
    if (!haveGpu()) GTEST_SKIP() << "no CUDA device on this machine";
    Dataset& ds = datasets()[0];
    cuda::CudaRendererOptions options;
    options.poolBytes = 2ull << 20; // 60 % for split bricks: 4 of 32^3
    auto gpu = cuda::makeCudaRenderer(options);
    View view = orbitView(ds.store->volume(), 40.f, 20.f, 1.f);
    view.tolerance = 1.f;
    view.width = 160;
    view.height = 120;
    RenderResult r = gpu->render(*ds.store, view);
    EXPECT_FALSE(r.stats.final);
    EXPECT_GT(r.stats.bricksMissing, 0);
    // Coarse stand-ins still cover the volume: the silhouette is there.
    View coarse = view;
    coarse.tolerance = 1e6f;
    RenderResult c = makeRenderer("cpu")->render(*ds.store, coarse);
    std::int64_t differ = 0;
    for (std::size_t p = 3; p < r.image.rgba.size(); p += 4)
        differ += (r.image.rgba[p - 3] > 8) != (c.image.rgba[p - 3] > 8);
    EXPECT_LT(differ, std::int64_t(r.image.rgba.size() / 4 / 20));
}

} // namespace svr
