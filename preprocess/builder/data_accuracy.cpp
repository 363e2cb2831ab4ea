#include "builder/data_accuracy.h"

#include <atomic>
#include <cmath>
#include <memory>
#include <mutex>

#include "core/error.h"
#include "core/progress.h"
#include "core/thread_pool.h"

namespace svr {

namespace {

struct BrickLookup {
    BrickPtr brick;
    BrickKey key;
    bool valid = false;
};

// The brick holding level-`level` voxel (i, j, k), cached while a row stays in it.
const Brick& brickFor(BrickProvider& store, BrickLookup& cache, Method method, int level,
                      std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t edge = store.geometry().brickEdge;
    BrickKey key{method, std::uint8_t(level), std::uint32_t(i / edge), std::uint32_t(j / edge),
                 std::uint32_t(k / edge)};
    if (!cache.valid || cache.key != key) {
        cache.brick = store.brick(key);
        cache.key = key;
        cache.valid = true;
    }
    return *cache.brick;
}

std::size_t voxelIndex(const Brick& b, std::int64_t i, std::int64_t j, std::int64_t k) {
    const std::int64_t s = b.stride();
    return std::size_t(((k + b.apron) * s + (j + b.apron)) * s + (i + b.apron));
}

std::uint16_t valueIn(const Brick& b, std::int64_t i, std::int64_t j, std::int64_t k) {
    return b.uniform ? b.uniformValue : b.values[voxelIndex(b, i, j, k)];
}

std::uint16_t reconstruct(BrickProvider& store, BrickLookup& cache, Method method, int level,
                          std::int64_t x, std::int64_t y, std::int64_t z) {
    const std::int64_t edge = store.geometry().brickEdge;
    const double scale = 1.0 / double(std::int64_t(1) << level);
    // The level-0 voxel centre in level-L voxel units.
    const double ux = (double(x) + 0.5) * scale, uy = (double(y) + 0.5) * scale, uz = (double(z) + 0.5) * scale;
    if (method != Method::Linear) {
        const std::int64_t i = std::int64_t(ux), j = std::int64_t(uy), k = std::int64_t(uz);
        const Brick& b = brickFor(store, cache, method, level, i, j, k);
        const std::int64_t li = i % edge, lj = j % edge, lk = k % edge;
        if (method == Method::Nearest) return valueIn(b, li, lj, lk);
        if (b.uniform) return b.uniformValue;
        const SplitVoxel& v = b.split[voxelIndex(b, li, lj, lk)];
        if (v.uniform()) return v.front;
        Vec3 p(float(ux - (double(i) + 0.5)), float(uy - (double(j) + 0.5)), float(uz - (double(k) + 0.5)));
        return dot(decodePlaneNormal(v.plane), p) > decodePlaneOffset(v.plane) ? v.front : v.back;
    }
    // Trilinear: sample positions are voxel centres of level L; the brick of the base corner
    // holds all 8 thanks to its one-voxel apron.
    const double fx = ux - 0.5, fy = uy - 0.5, fz = uz - 0.5;
    const auto& dims = store.geometry().voxels[std::size_t(level)];
    const std::int64_t i0 = std::int64_t(std::floor(fx)), j0 = std::int64_t(std::floor(fy)), k0 = std::int64_t(std::floor(fz));
    const double tx = fx - double(i0), ty = fy - double(j0), tz = fz - double(k0);
    const std::int64_t ci = std::max<std::int64_t>(0, std::min(i0, dims[0] - 1));
    const std::int64_t cj = std::max<std::int64_t>(0, std::min(j0, dims[1] - 1));
    const std::int64_t ck = std::max<std::int64_t>(0, std::min(k0, dims[2] - 1));
    const Brick& b = brickFor(store, cache, method, level, ci, cj, ck);
    const std::int64_t bi = (ci / edge) * edge, bj = (cj / edge) * edge, bk = (ck / edge) * edge;
    double sum = 0.0;
    for (int c = 0; c < 8; ++c) {
        std::int64_t i = i0 + (c & 1), j = j0 + ((c >> 1) & 1), k = k0 + (c >> 2);
        double w = ((c & 1) ? tx : 1 - tx) * (((c >> 1) & 1) ? ty : 1 - ty) * ((c >> 2) ? tz : 1 - tz);
        // Clamp to the volume like the builder's aprons do, then to the brick's apron.
        i = std::max<std::int64_t>(0, std::min(i, dims[0] - 1)) - bi;
        j = std::max<std::int64_t>(0, std::min(j, dims[1] - 1)) - bj;
        k = std::max<std::int64_t>(0, std::min(k, dims[2] - 1)) - bk;
        i = std::max<std::int64_t>(-1, std::min<std::int64_t>(i, edge));
        j = std::max<std::int64_t>(-1, std::min<std::int64_t>(j, edge));
        k = std::max<std::int64_t>(-1, std::min<std::int64_t>(k, edge));
        sum += w * double(valueIn(b, i, j, k));
    }
    return std::uint16_t(std::lround(sum));
}

} // namespace

std::uint16_t reconstructAt(BrickProvider& store, Method method, int level, std::int64_t x,
                            std::int64_t y, std::int64_t z) {
    BrickLookup cache;
    return reconstruct(store, cache, method, level, x, y, z);
}

std::vector<LevelAccuracy> measureAccuracy(BrickProvider& store, VolumeSource& original, int stride,
                                           unsigned threads, bool showProgress) {
    const VolumeInfo& info = original.info();
    const LevelGeometry& g = store.geometry();
    if (info.dims != store.volume().dims)
        throw Error("the original volume's dims do not match the dataset's");
    if (stride < 1) throw Error("--accuracy-stride must be at least 1");
    const double slope = store.volume().mapping.slope;

    struct Accumulator {
        std::int64_t samples = 0, wrong = 0, foreground = 0, lost = 0, gained = 0;
        double squared = 0.0;
    };
    const int levels = g.levelCount;
    std::vector<Accumulator> totals(std::size_t(levels * kMethodCount));
    std::mutex totalsMutex;
    ThreadPool pool(threads);
    std::vector<std::uint16_t> slice(std::size_t(info.sliceVoxels()));
    std::unique_ptr<ProgressBar> bar;
    if (showProgress) bar = std::make_unique<ProgressBar>("accuracy", std::uint64_t(info.dims[2]), "slices");
    original.rewind();
    for (std::int64_t z = 0; z < info.dims[2]; ++z) {
        original.readSlices(z, 1, slice.data());
        if (z % stride) { if (bar) bar->add(1); continue; }
        const std::int64_t rows = (info.dims[1] + stride - 1) / stride;
        pool.parallelFor(rows, [&](std::int64_t row) {
            const std::int64_t y = row * stride;
            std::vector<Accumulator> local(totals.size());
            for (int level = 1; level < levels; ++level) {
                for (int m = 0; m < kMethodCount; ++m) {
                    BrickLookup cache;
                    Accumulator& acc = local[std::size_t(level * kMethodCount + m)];
                    for (std::int64_t x = 0; x < info.dims[0]; x += stride) {
                        std::uint16_t truth = slice[std::size_t(y * info.dims[0] + x)];
                        std::uint16_t got = reconstruct(store, cache, Method(m), level, x, y, z);
                        double diff = double(got) - double(truth);
                        acc.squared += diff * diff;
                        acc.wrong += got != truth;
                        acc.foreground += truth != 0;
                        acc.lost += truth != 0 && got == 0;
                        acc.gained += truth == 0 && got != 0;
                        ++acc.samples;
                    }
                }
            }
            std::lock_guard<std::mutex> lock(totalsMutex);
            for (std::size_t i = 0; i < totals.size(); ++i) {
                totals[i].samples += local[i].samples;
                totals[i].wrong += local[i].wrong;
                totals[i].squared += local[i].squared;
                totals[i].foreground += local[i].foreground;
                totals[i].lost += local[i].lost;
                totals[i].gained += local[i].gained;
            }
        }, 1);
        if (bar) bar->add(1);
    }
    if (bar) bar->finish();
    std::vector<LevelAccuracy> out;
    for (int level = 1; level < levels; ++level) {
        for (int m = 0; m < kMethodCount; ++m) {
            const Accumulator& acc = totals[std::size_t(level * kMethodCount + m)];
            LevelAccuracy a;
            a.level = level;
            a.method = Method(m);
            a.samples = acc.samples;
            a.rmse = acc.samples ? std::sqrt(acc.squared / double(acc.samples)) * std::fabs(slope) : 0.0;
            a.misclassified = acc.samples ? double(acc.wrong) / double(acc.samples) : 0.0;
            if (acc.foreground > 0) {
                a.foregroundLost = double(acc.lost) / double(acc.foreground);
                a.foregroundGained = double(acc.gained) / double(acc.foreground);
            }
            out.push_back(a);
        }
    }
    return out;
}

} // namespace svr
