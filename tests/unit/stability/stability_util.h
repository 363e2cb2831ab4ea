// Helpers for the stability tests (SPEC §9, "stability where methods fail"): small datasets
// built by the real builder into temporary directories, renders with the float image, and the
// checks every case shares (finite, alpha in [0, 1], no hole against an analytic alpha).
#pragma once

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <unistd.h>

#include "builder/octree_builder.h"
#include "render/cpu_renderer.h"
#include "render/renderer.h"
#include "store/brick_store.h"
#include "function_source.h"
#include "test_views.h"
#include "volume/volume_source.h"

namespace svr::stability {

using test::FunctionSource;
using test::orthographicView;
using test::perspectiveView;

// The backend under test: the CPU one, or the one SVR_TEST_BACKEND names ("cuda" on the GPU
// machine), so the same cases check both.
inline std::unique_ptr<Renderer> makeTestRenderer() {
    const char* backend = std::getenv("SVR_TEST_BACKEND");
    return makeRenderer(backend && *backend ? backend : "cpu", 2);
}

inline VolumeInfo info8(std::int64_t w, std::int64_t h, std::int64_t d,
                        std::array<double, 3> spacing = {1.0, 1.0, 1.0},
                        VolumeKind kind = VolumeKind::Scalar) {
    VolumeInfo info;
    info.dims = {w, h, d};
    info.spacing = spacing;
    info.kind = kind;
    info.storedBits = 8;
    info.sourceType = VoxelType::UInt8;
    return info;
}

// A dataset in a fresh temporary directory, removed with the object.
struct TempDataset {
    std::string dir;
    std::shared_ptr<BrickStore> store;
    ~TempDataset() {
        store.reset();
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
    }
};

inline std::unique_ptr<TempDataset> buildTemp(VolumeSource& source, int brickEdge = 8) {
    static int counter = 0;
    auto t = std::make_unique<TempDataset>();
    t->dir = (std::filesystem::temp_directory_path() /
              ("svr-stability-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                 .string();
    std::filesystem::remove_all(t->dir);
    BuildOptions options;
    options.brickEdge = brickEdge;
    options.showProgress = false;
    options.threads = 2;
    buildDataset(source, t->dir, options);
    StoreOptions so;
    so.cacheBytes = 64ull << 20;
    t->store = BrickStore::open(t->dir, so);
    return t;
}

inline std::unique_ptr<TempDataset> buildFunction(const VolumeInfo& info, FunctionSource::Function f,
                                                  int brickEdge = 8) {
    FunctionSource source(info, std::move(f));
    return buildTemp(source, brickEdge);
}

inline RenderResult renderF(Renderer& r, BrickProvider& p, View v, Method m, float tau,
                            bool skipEmpty = true) {
    v.method = m;
    v.tolerance = tau;
    RenderOptions o;
    o.floatImage = true;
    o.skipEmpty = skipEmpty;
    return r.render(p, v, o);
}

// No NaN, no infinity, alpha in [0, 1], colour non-negative: what every frame must satisfy.
inline ::testing::AssertionResult sane(const RenderResult& r) {
    const std::vector<float>& f = r.image.rgbaF;
    if (f.size() != std::size_t(r.image.width) * r.image.height * 4)
        return ::testing::AssertionFailure() << "float image missing";
    for (std::size_t i = 0; i < f.size(); ++i) {
        if (!std::isfinite(f[i])) return ::testing::AssertionFailure() << "non-finite at " << i;
        if (f[i] < -1e-6f) return ::testing::AssertionFailure() << "negative at " << i;
        if (i % 4 == 3 && f[i] > 1.f + 1e-5f)
            return ::testing::AssertionFailure() << "alpha " << f[i] << " at " << i;
    }
    return ::testing::AssertionSuccess();
}

// A TF with the same opacity `a` per voxel for every value (colour red -> blue), so a ray's
// alpha depends only on its path length through the volume: 1 - (1 - a)^(L / min spacing).
inline TransferFunctionSpec constantOpacity(float a) {
    TransferFunctionSpec s;
    s.colors = {ColorPoint{0, 1.f, 0.1f, 0.1f}, ColorPoint{255, 0.1f, 0.1f, 1.f}};
    s.opacities = {OpacityPoint{0, a}, OpacityPoint{255, a}};
    return s;
}

// The alpha a constant-opacity volume must give for each pixel: the exact path length of the
// pixel's ray through the box [0, dims * spacing] (from the eye when it starts inside).
inline std::vector<float> analyticAlpha(const View& view, const VolumeInfo& volume, float a) {
    Camera cam = Camera::make(view.camera, view.width, view.height);
    double minSpacing = std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    double sigma = -std::log(1.0 - double(a)) / minSpacing;
    std::vector<float> out(std::size_t(view.width) * view.height, 0.f);
    for (int y = 0; y < view.height; ++y)
        for (int x = 0; x < view.width; ++x) {
            Vec3 o, d;
            cam.ray(x, y, o, d);
            double t0 = 0.0, t1 = 1e30;
            for (int k = 0; k < 3; ++k) {
                double hi = double(volume.dims[std::size_t(k)]) * volume.spacing[std::size_t(k)];
                if (std::fabs(d[k]) < 1e-20) {
                    if (o[k] < 0.0 || o[k] >= hi) t1 = -1.0;
                    continue;
                }
                double ta = (0.0 - o[k]) / d[k], tb = (hi - o[k]) / d[k];
                if (ta > tb) std::swap(ta, tb);
                t0 = std::max(t0, ta);
                t1 = std::min(t1, tb);
            }
            double len = std::max(0.0, t1 - t0);
            out[std::size_t(y) * view.width + x] = float(1.0 - std::exp(-sigma * len));
        }
    return out;
}

// Every pixel's alpha matches the analytic value (early termination at 0.99 allowed): no hole,
// no crack, no double counting. Returns the number of bad pixels.
inline int countHoles(const RenderResult& r, const std::vector<float>& expected, float tol = 2e-3f) {
    int bad = 0;
    for (std::size_t i = 0; i < expected.size(); ++i) {
        float a = r.image.rgbaF[4 * i + 3], e = expected[i];
        bool ok = e < 0.99f ? std::fabs(a - e) <= tol : (a >= 0.99f - tol && a <= e + tol);
        bad += !ok;
    }
    return bad;
}

constexpr Method kMethods[] = {Method::Split, Method::Nearest, Method::Linear};
constexpr float kTaus[] = {0.f, 1.f, 4.f, 16.f, 1e6f};

inline std::int64_t coverage(const RenderResult& r, float threshold = 0.5f) {
    std::int64_t n = 0;
    for (std::size_t i = 3; i < r.image.rgbaF.size(); i += 4) n += r.image.rgbaF[i] > threshold;
    return n;
}

} // namespace svr::stability
