// The streaming builder against an in-memory reference pyramid: every voxel of every brick of
// every level and method, aprons included, must match what the definitions give.
#include "builder/octree_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <random>

#include "builder/downsample.h"
#include "builder/split_fit.h"
#include "core/error.h"
#include "function_source.h"
#include "store/brick_store.h"
#include "store/store_format.h"

namespace svr {

namespace {

namespace fs = std::filesystem;

// A build without a progress bar; threads 0: one per core.
BuildOptions quietBuild(int brickEdge, unsigned threads = 0) {
    BuildOptions options;
    options.brickEdge = brickEdge;
    options.showProgress = false;
    options.threads = threads;
    return options;
}

std::string freshDir(const std::string& name) {
    fs::path p = fs::path(::testing::TempDir()) / ("svr_build_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(p);
    return p.string();
}

// A full level of one representation, held in memory.
template <typename T>
struct Grid {
    std::int64_t w = 0, h = 0, d = 0;
    std::vector<T> v;
    const T& at(std::int64_t x, std::int64_t y, std::int64_t z) const {
        auto c = [](std::int64_t a, std::int64_t n) { return a < 0 ? 0 : (a >= n ? n - 1 : a); };
        return v[std::size_t((c(z, d) * h + c(y, h)) * w + c(x, w))];
    }
};

struct Reference {
    std::vector<Grid<std::uint16_t>> nearest, linear;
    std::vector<Grid<SplitVoxel>> split;
};

Reference buildReference(const VolumeInfo& info, const test::FunctionSource::Function& f,
                         const LevelGeometry& g, const FitParams& fit) {
    Reference r;
    Grid<std::uint16_t> base{info.dims[0], info.dims[1], info.dims[2], {}};
    for (std::int64_t z = 0; z < base.d; ++z)
        for (std::int64_t y = 0; y < base.h; ++y)
            for (std::int64_t x = 0; x < base.w; ++x) base.v.push_back(f(x, y, z));
    Grid<SplitVoxel> splitBase{base.w, base.h, base.d, {}};
    for (auto v : base.v) splitBase.v.push_back(makeUniformVoxel(v));
    r.nearest.push_back(base);
    r.linear.push_back(base);
    r.split.push_back(splitBase);
    for (int level = 1; level < g.levelCount; ++level) {
        const auto& n0 = r.nearest.back();
        const auto& l0 = r.linear.back();
        const auto& s0 = r.split.back();
        const auto& dims = g.voxels[std::size_t(level)];
        Grid<std::uint16_t> n{dims[0], dims[1], dims[2], {}}, l = n;
        Grid<SplitVoxel> s{dims[0], dims[1], dims[2], {}};
        for (std::int64_t z = 0; z < n.d; ++z)
            for (std::int64_t y = 0; y < n.h; ++y)
                for (std::int64_t x = 0; x < n.w; ++x) {
                    std::uint16_t nc[8], lc[8];
                    for (int c = 0; c < 8; ++c) {
                        nc[c] = n0.at(2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + (c >> 2));
                        lc[c] = l0.at(2 * x + (c & 1), 2 * y + ((c >> 1) & 1), 2 * z + (c >> 2));
                    }
                    n.v.push_back(fit.label ? majorityOf8(nc) : medianOf8(nc));
                    l.v.push_back(averageOf8(lc));
                    FitWindow window;
                    for (int k = 0; k < 6; ++k)
                        for (int j = 0; j < 6; ++j)
                            for (int i = 0; i < 6; ++i)
                                window.voxels[(k * 6 + j) * 6 + i] = s0.at(2 * x - 2 + i, 2 * y - 2 + j, 2 * z - 2 + k);
                    s.v.push_back(fitSplitVoxel(window, fit));
                }
        r.nearest.push_back(std::move(n));
        r.linear.push_back(std::move(l));
        r.split.push_back(std::move(s));
    }
    return r;
}

void expectDatasetMatches(const std::string& dir, const Reference& ref, bool label) {
    StoreOptions asWritten;
    asWritten.shadingNormals = asWritten.nearestApron = false; // the builder's bricks, not what the store adds from neighbours
    auto store = BrickStore::open(dir, asWritten);
    const LevelGeometry& g = store->geometry();
    int compared = 0;
    for (int level = 0; level < g.levelCount; ++level) {
        const auto& b = g.bricks[std::size_t(level)];
        for (std::int64_t bz = 0; bz < b[2]; ++bz)
            for (std::int64_t by = 0; by < b[1]; ++by)
                for (std::int64_t bx = 0; bx < b[0]; ++bx)
                    for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
                        BrickKey key{m, std::uint8_t(level), std::uint32_t(bx), std::uint32_t(by), std::uint32_t(bz)};
                        BrickPtr brick = store->brick(key);
                        ASSERT_TRUE(store->node(key).exists());
                        const int s = brick->stride(), a = brick->apron;
                        for (int k = 0; k < s; ++k)
                            for (int j = 0; j < s; ++j)
                                for (int i = 0; i < s; ++i) {
                                    std::int64_t x = bx * g.brickEdge + i - a, y = by * g.brickEdge + j - a,
                                                 z = bz * g.brickEdge + k - a;
                                    std::size_t o = std::size_t((k * s + j) * s + i);
                                    if (m == Method::Split) {
                                        SplitVoxel want = ref.split[std::size_t(level)].at(x, y, z);
                                        SplitVoxel got = brick->uniform ? makeUniformVoxel(brick->uniformValue) : brick->split[o];
                                        ASSERT_EQ(got.front, want.front) << "split L" << level << " " << x << "," << y << "," << z;
                                        ASSERT_EQ(got.back, want.back);
                                        ASSERT_EQ(got.plane, want.plane);
                                    } else {
                                        const auto& grid = m == Method::Nearest ? ref.nearest[std::size_t(level)]
                                                                                : ref.linear[std::size_t(level)];
                                        std::uint16_t got = brick->uniform ? brick->uniformValue : brick->values[o];
                                        ASSERT_EQ(got, grid.at(x, y, z)) << toString(m) << " L" << level << " " << x << "," << y << "," << z;
                                    }
                                }
                        ++compared;
                    }
    }
    EXPECT_GT(compared, 3 * 8);
    (void)label;
}

std::uint16_t sceneValue(std::int64_t x, std::int64_t y, std::int64_t z) {
    // Two materials split by an oblique plane, a sphere of a third, and mild deterministic noise.
    double p = 0.6 * double(x) + 0.3 * double(y) - 0.5 * double(z);
    double dx = double(x) - 40, dy = double(y) - 20, dz = double(z) - 18;
    std::uint16_t v = p > 5 ? 180 : 40;
    if (dx * dx + dy * dy + dz * dz < 100) v = 250;
    std::uint32_t h = std::uint32_t(x * 73856093u ^ y * 19349663u ^ z * 83492791u);
    return std::uint16_t(v + (h >> 7) % 5);
}

} // namespace

TEST(BuildPipeline, ScalarBricksMatchTheDefinitionsAtEveryLevel) {
    VolumeInfo info = test::smallInfo(70, 45, 37);
    test::FunctionSource source(info, sceneValue);
    const BuildOptions options = quietBuild(16, 2);
    std::string dir = freshDir("scalar");
    BuildReport report = buildDataset(source, dir, options);
    FitParams fit;
    fit.threshold = 10.f;
    Reference ref = buildReference(info, sceneValue, makeLevelGeometry(info.dims, 16), fit);
    expectDatasetMatches(dir, ref, false);

    const DatasetMetadata& meta = report.metadata;
    EXPECT_EQ(meta.geometry.levelCount, 4);
    EXPECT_EQ(meta.minStored, 40u);
    EXPECT_LE(meta.maxStored, 254u);
    std::uint64_t total = 0;
    for (auto c : meta.histogram) total += c;
    EXPECT_EQ(total, std::uint64_t(info.voxelCount()));
    EXPECT_GT(report.splitPercent, 0.0); // the plane and the sphere must split some voxels
    EXPECT_GT(report.databaseBytes, 0u);
    fs::remove_all(dir);
}

// The row writer has a brick row's bricks cut, encoded and stored on the pool, in whatever order
// the threads reach them: the dataset must not depend on how many threads did it. One thread
// and five give the same bricks and nodes.
TEST(BuildPipeline, BricksDoNotDependOnTheThreadCount) {
    VolumeInfo info = test::smallInfo(70, 45, 37);
    std::string dirs[2] = {freshDir("threads1"), freshDir("threads5")};
    std::uint64_t databaseBytes[2] = {};
    const unsigned threads[2] = {1, 5};
    for (int i = 0; i < 2; ++i) {
        test::FunctionSource source(info, sceneValue);
        databaseBytes[i] = buildDataset(source, dirs[i], quietBuild(8, threads[i])).databaseBytes;
    }
    EXPECT_EQ(databaseBytes[0], databaseBytes[1]);
    StoreOptions asWritten;
    asWritten.shadingNormals = asWritten.nearestApron = false;
    auto one = BrickStore::open(dirs[0], asWritten), five = BrickStore::open(dirs[1], asWritten);
    const LevelGeometry& g = one->geometry();
    ASSERT_EQ(g.levelCount, five->geometry().levelCount);
    int compared = 0;
    for (int level = 0; level < g.levelCount; ++level) {
        const auto& b = g.bricks[std::size_t(level)];
        for (std::int64_t i = 0; i < b[0] * b[1] * b[2]; ++i)
            for (Method m : {Method::Split, Method::Nearest, Method::Linear}) {
                BrickKey key{m, std::uint8_t(level), std::uint32_t(i % b[0]),
                             std::uint32_t(i / b[0] % b[1]), std::uint32_t(i / (b[0] * b[1]))};
                const NodeInfo n1 = one->node(key), n5 = five->node(key);
                ASSERT_TRUE(n1.exists()) << store::brickName(key);
                ASSERT_EQ(n1.flags, n5.flags) << store::brickName(key);
                ASSERT_EQ(n1.minValue, n5.minValue) << store::brickName(key);
                ASSERT_EQ(n1.maxValue, n5.maxValue) << store::brickName(key);
                BrickPtr a = one->brick(key), c = five->brick(key);
                ASSERT_EQ(a->uniform, c->uniform) << store::brickName(key);
                ASSERT_EQ(a->uniformValue, c->uniformValue) << store::brickName(key);
                ASSERT_EQ(a->values, c->values) << store::brickName(key);
                ASSERT_EQ(a->split.size(), c->split.size()) << store::brickName(key);
                for (std::size_t v = 0; v < a->split.size(); ++v) {
                    ASSERT_EQ(a->split[v].front, c->split[v].front) << store::brickName(key) << " voxel " << v;
                    ASSERT_EQ(a->split[v].back, c->split[v].back) << store::brickName(key) << " voxel " << v;
                    ASSERT_EQ(a->split[v].plane, c->split[v].plane) << store::brickName(key) << " voxel " << v;
                }
                ++compared;
            }
    }
    EXPECT_EQ(compared, 3 * [&] {
        int bricks = 0;
        for (int level = 0; level < g.levelCount; ++level) bricks += int(g.brickCount(level));
        return bricks;
    }());
    for (const std::string& dir : dirs) fs::remove_all(dir);
}

// --timings: each part is one thread's wall time (the stores take turns, so theirs is one
// thread's too), so none exceeds the build's; and the parts that every build has are there.
TEST(BuildPipeline, TimingsArePartsOfTheBuildsWallTime) {
    VolumeInfo info = test::smallInfo(70, 45, 37);
    test::FunctionSource source(info, sceneValue);
    const std::string dir = freshDir("timings");
    const BuildReport report = buildDataset(source, dir, quietBuild(8, 3));
    const BuildTimings& t = report.timings;
    for (double part : {t.readerBusy, t.readerWait, t.childSlices, t.rowsOnPipeline, t.rowsOnWriter,
                        t.stores, t.finish}) {
        EXPECT_GE(part, 0.0);
        EXPECT_LE(part, report.seconds);
    }
    EXPECT_GT(t.readerBusy, 0.0);
    EXPECT_GT(t.childSlices, 0.0);
    EXPECT_GT(t.rowsOnPipeline + t.rowsOnWriter, 0.0);
    EXPECT_GT(t.stores, 0.0);
    EXPECT_LE(t.stores, t.rowsOnPipeline + t.rowsOnWriter); // stores happen inside row jobs
    fs::remove_all(dir);
}

TEST(BuildPipeline, LabelsAreNeverAveragedInSplitOrNearest) {
    VolumeInfo info = test::smallInfo(40, 33, 29, VolumeKind::Label);
    auto labels = [](std::int64_t x, std::int64_t y, std::int64_t z) -> std::uint16_t {
        if ((x - 20) * (x - 20) + (y - 16) * (y - 16) + (z - 14) * (z - 14) < 81) return 7;
        return x + y > 40 ? 3 : 1;
    };
    test::FunctionSource source(info, labels);
    std::string dir = freshDir("labels");
    buildDataset(source, dir, quietBuild(8));
    FitParams fit;
    fit.label = true;
    Reference ref = buildReference(info, labels, makeLevelGeometry(info.dims, 8), fit);
    expectDatasetMatches(dir, ref, true);
    StoreOptions asWritten;
    asWritten.shadingNormals = asWritten.nearestApron = false; // the builder's bricks, not what the store adds from neighbours
    auto store = BrickStore::open(dir, asWritten);
    for (int level = 1; level < store->geometry().levelCount; ++level) {
        BrickPtr b = store->brick({Method::Split, std::uint8_t(level), 0, 0, 0});
        for (const SplitVoxel& v : b->split) {
            for (std::uint16_t value : {v.front, v.back})
                ASSERT_TRUE(value == 1 || value == 3 || value == 7) << value;
        }
    }
    fs::remove_all(dir);
}

TEST(BuildPipeline, MemoryLimitIsObeyedWithAClearError) {
    VolumeInfo info = test::smallInfo(512, 512, 64);
    test::FunctionSource source(info, [](std::int64_t, std::int64_t, std::int64_t) -> std::uint16_t { return 1; });
    BuildOptions options;
    options.memoryLimitMB = 8;
    options.showProgress = false;
    std::string dir = freshDir("limit");
    try {
        buildDataset(source, dir, options);
        FAIL() << "expected the memory limit to refuse the build";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("--memory-limit"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(dir));
    EXPECT_GT(estimateBuildMemory({1911, 1908, 1813}, 32), 512ull << 20);
    EXPECT_LT(estimateBuildMemory({1911, 1908, 1813}, 32), 2048ull << 20);
}

TEST(BuildPipeline, ThresholdScalesWithTheRangeOf16BitData) {
    VolumeInfo info = test::smallInfo(4, 4, 4);
    EXPECT_FLOAT_EQ(defaultThreshold(info, 0, 255), 10.f);
    info.storedBits = 16;
    EXPECT_NEAR(defaultThreshold(info, 31744, 35754), 10.f / 255.f * 4010.f, 1e-3);
}

} // namespace svr
