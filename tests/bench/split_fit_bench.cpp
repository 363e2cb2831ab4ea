// Single-thread throughput of the split-voxel fit (SPEC §4) for the window kinds the builder
// meets, and of splitParts; prints a table. The windows are generated once (fixed seeds), then
// fitted round-robin for about `--seconds` of thread CPU time each. `--kernel baseline` or
// `--kernel avx2` times one build of the fit instead of the one fitSplitVoxel picks.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <ctime>
#include <vector>

#include "builder/split_fit.h"
#include "builder/split_fit_kernels.h"

using namespace svr;

namespace {

constexpr int kWindows = 512;

SplitVoxel (*gFit)(const FitWindow&, const FitParams&) = fitSplitVoxel;

Vec3 childCentre(int i, int j, int k) {
    return Vec3((float(i) - 2.5f) * 0.5f, (float(j) - 2.5f) * 0.5f, (float(k) - 2.5f) * 0.5f);
}

Vec3 randomNormal(std::mt19937& rng) {
    std::normal_distribution<float> gauss;
    Vec3 n;
    do n = Vec3(gauss(rng), gauss(rng), gauss(rng));
    while (length(n) < 1e-3f);
    return normalize(n);
}

// A plane through the parent cube; children partial-volume mixed, or split when `split`.
FitWindow planeWindow(std::mt19937& rng, bool split, bool label) {
    const Vec3 n = randomNormal(rng);
    const float half = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    std::uniform_real_distribution<float> offset(-0.8f * half, 0.8f * half);
    const float d = offset(rng);
    const std::uint16_t front = label ? 4 : 190, back = label ? 9 : 40;
    FitWindow w;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                const float local = (d - dot(n, childCentre(i, j, k))) * 2.f;
                SplitVoxel& v = w.voxels[(k * 6 + j) * 6 + i];
                if (local <= -half || local >= half) { // the child cube misses the plane
                    v = makeUniformVoxel(local < 0.f ? front : back);
                } else if (split) {
                    v = makeSplitVoxel(front, back, n, local);
                } else if (label) {
                    v = makeUniformVoxel(local < 0.f ? front : back);
                } else {
                    const float f = splitParts(makeSplitVoxel(1, 0, n, local)).frontFraction;
                    v = makeUniformVoxel(std::uint16_t(std::lround(back + f * (front - back))));
                }
            }
    return w;
}

std::vector<FitWindow> makeWindows(const std::function<FitWindow(std::mt19937&)>& make,
                                   unsigned seed) {
    std::mt19937 rng(seed);
    std::vector<FitWindow> windows;
    windows.reserve(kWindows);
    for (int i = 0; i < kWindows; ++i) windows.push_back(make(rng));
    return windows;
}

// Thread CPU time, so that other work on shared cores does not skew the rates.
double now() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return double(t.tv_sec) + 1e-9 * double(t.tv_nsec);
}

struct Row {
    std::string name;
    double perSecond = 0;
    double splitShare = 0;
};

Row timeFits(const char* name, const std::vector<FitWindow>& windows, const FitParams& params,
             double seconds) {
    long long calls = 0, split = 0;
    unsigned checksum = 0;
    const double start = now();
    double elapsed = 0;
    do {
        for (const FitWindow& w : windows) {
            const SplitVoxel v = gFit(w, params);
            checksum += v.plane + v.front;
            split += !v.uniform();
        }
        calls += static_cast<long long>(windows.size());
        elapsed = now() - start;
    } while (elapsed < seconds);
    if (checksum == 1u) std::printf(" ");
    return {name, double(calls) / elapsed, double(split) / double(calls)};
}

} // namespace

int main(int argc, char** argv) {
    double seconds = 0.5;
    for (int i = 1; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--seconds") == 0) seconds = std::atof(argv[i + 1]);
    const char* kernel = "auto";
    for (int i = 1; i + 1 < argc; ++i)
        if (std::strcmp(argv[i], "--kernel") == 0) kernel = argv[i + 1];
    if (std::strcmp(kernel, "baseline") == 0) {
        gFit = fitSplitVoxelBaseline;
    } else if (std::strcmp(kernel, "avx2") == 0) {
        if (!fitAvx2Available()) {
            std::fprintf(stderr, "split_fit_bench: this CPU has no AVX2\n");
            return 1;
        }
        gFit = fitSplitVoxelAvx2;
    } else if (std::strcmp(kernel, "auto") != 0) {
        std::fprintf(stderr, "split_fit_bench: --kernel is baseline, avx2 or auto\n");
        return 1;
    } else {
        kernel = fitAvx2Available() ? "auto (avx2)" : "auto (baseline)";
    }
    std::printf("kernel: %s\n", kernel);

    FitParams scalar, label;
    label.label = true;
    std::vector<Row> rows;

    rows.push_back(timeFits("uniform windows", makeWindows([](std::mt19937& rng) {
        FitWindow w;
        const std::uint16_t value = std::uint16_t(rng() % 256);
        for (SplitVoxel& v : w.voxels) v = makeUniformVoxel(value);
        return w;
    }, 1), scalar, seconds));
    rows.push_back(timeFits("noise +-4 (range < threshold)", makeWindows([](std::mt19937& rng) {
        FitWindow w;
        for (SplitVoxel& v : w.voxels) v = makeUniformVoxel(std::uint16_t(96 + rng() % 9));
        return w;
    }, 2), scalar, seconds));
    rows.push_back(timeFits("noise sigma 3 (two-means < thr.)", makeWindows([](std::mt19937& rng) {
        std::normal_distribution<float> gauss(100.f, 3.f);
        FitWindow w;
        for (SplitVoxel& v : w.voxels) v = makeUniformVoxel(std::uint16_t(std::lround(gauss(rng))));
        return w;
    }, 3), scalar, seconds));
    rows.push_back(timeFits("scalar planes, partial volume",
                            makeWindows([](std::mt19937& rng) { return planeWindow(rng, false, false); }, 4),
                            scalar, seconds));
    rows.push_back(timeFits("scalar planes + noise sigma 3", makeWindows([](std::mt19937& rng) {
        std::normal_distribution<float> gauss(0.f, 3.f);
        FitWindow w = planeWindow(rng, false, false);
        for (SplitVoxel& v : w.voxels)
            v = makeUniformVoxel(std::uint16_t(std::lround(std::fmax(0.f, v.front + gauss(rng)))));
        return w;
    }, 5), scalar, seconds));
    rows.push_back(timeFits("scalar planes, split children",
                            makeWindows([](std::mt19937& rng) { return planeWindow(rng, true, false); }, 6),
                            scalar, seconds));
    rows.push_back(timeFits("uniform label windows", makeWindows([](std::mt19937& rng) {
        FitWindow w;
        const std::uint16_t value = std::uint16_t(rng() % 100);
        for (SplitVoxel& v : w.voxels) v = makeUniformVoxel(value);
        return w;
    }, 7), label, seconds));
    rows.push_back(timeFits("label planes",
                            makeWindows([](std::mt19937& rng) { return planeWindow(rng, false, true); }, 8),
                            label, seconds));
    rows.push_back(timeFits("label planes, split children",
                            makeWindows([](std::mt19937& rng) { return planeWindow(rng, true, true); }, 9),
                            label, seconds));

    // splitParts on random split voxels.
    {
        std::mt19937 rng(10);
        std::uniform_real_distribution<float> offset(-kSplitOffsetRange, kSplitOffsetRange);
        std::vector<SplitVoxel> voxels;
        for (int i = 0; i < 4096; ++i)
            voxels.push_back(makeSplitVoxel(200, 10, randomNormal(rng), offset(rng)));
        long long calls = 0;
        float sum = 0.f;
        const double start = now();
        double elapsed = 0;
        do {
            for (const SplitVoxel& v : voxels) sum += splitParts(v).frontFraction;
            calls += static_cast<long long>(voxels.size());
            elapsed = now() - start;
        } while (elapsed < seconds);
        if (sum == -1.f) std::printf(" ");
        rows.push_back({"splitParts", double(calls) / elapsed, -1});
    }

    std::printf("%-36s %14s %10s %8s\n", "case (single thread)", "calls/s", "ns/call", "split");
    for (const Row& r : rows) {
        if (r.splitShare >= 0)
            std::printf("%-36s %14.0f %10.1f %7.0f%%\n", r.name.c_str(), r.perSecond,
                        1e9 / r.perSecond, 100.0 * r.splitShare);
        else
            std::printf("%-36s %14.0f %10.1f %8s\n", r.name.c_str(), r.perSecond,
                        1e9 / r.perSecond, "-");
    }
    return 0;
}
