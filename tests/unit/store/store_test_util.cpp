#include "store_test_util.h"

#include <cmath>

#include <algorithm>
#include <atomic>

#include <unistd.h>

#include "store/store_format.h"

namespace svr::test {

namespace fs = std::filesystem;

ScratchDir::ScratchDir() {
    static std::atomic<int> counter{0};
    mPath = fs::temp_directory_path() /
            ("svr-store-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(mPath);
    fs::create_directories(mPath);
}

ScratchDir::~ScratchDir() {
    std::error_code ec;
    fs::remove_all(mPath, ec);
}

Brick makeBrick(const BrickKey& key, int edge, int bits, BrickStyle style, std::mt19937& rng) {
    Brick b;
    b.key = key;
    b.edge = edge;
    b.apron = key.method == Method::Linear ? 1 : 0;
    const std::uint32_t top = (1u << bits) - 1;
    std::uniform_int_distribution<std::uint32_t> any(0, top);
    if (style == BrickStyle::Uniform) {
        b.uniform = true;
        b.uniformValue = std::uint16_t(any(rng));
        b.minValue = b.maxValue = b.uniformValue;
        return b;
    }
    const std::size_t n = b.voxelCount();
    const int s = b.stride();
    const std::uint32_t base = any(rng) / 2;
    const std::uint16_t constant = std::uint16_t(any(rng));
    auto value = [&](std::size_t i) -> std::uint16_t {
        switch (style) {
        case BrickStyle::UniformUnflagged: return constant;
        case BrickStyle::Narrow: return std::uint16_t(std::min<std::uint32_t>(top, base + std::uint32_t(rng() % 200)));
        case BrickStyle::Smooth: {
            std::uint32_t x = std::uint32_t(i % std::size_t(s)), z = std::uint32_t(i / std::size_t(s * s));
            return std::uint16_t(std::min<std::uint32_t>(top, base + (x + z) * (top / 256 + 1)));
        }
        default: return std::uint16_t(any(rng));
        }
    };
    std::uniform_real_distribution<float> unit(-1.f, 1.f);
    for (std::size_t i = 0; i < n; ++i) {
        std::uint16_t f = value(i);
        if (key.method == Method::Split) {
            if (style != BrickStyle::UniformUnflagged && rng() % 3 == 0) {
                std::uint16_t back = value(i);
                if (back == f) back = std::uint16_t(f == top ? f - 1 : f + 1);
                Vec3 normal = normalize(Vec3(unit(rng), unit(rng), unit(rng) + 0.01f));
                b.split.push_back(makeSplitVoxel(f, back, normal, unit(rng) * 0.8f));
            } else {
                b.split.push_back(makeUniformVoxel(f));
            }
        } else {
            b.values.push_back(f);
        }
    }
    return b;
}

std::vector<SplitVoxel> expandSplit(const Brick& b) {
    if (b.uniform) return std::vector<SplitVoxel>(b.voxelCount(), makeUniformVoxel(b.uniformValue));
    return b.split;
}

std::vector<std::uint16_t> expandValues(const Brick& b) {
    if (b.uniform) return std::vector<std::uint16_t>(b.voxelCount(), b.uniformValue);
    return b.values;
}

bool sameBrick(const Brick& a, const Brick& b) {
    if (a.key != b.key || a.edge != b.edge || a.apron != b.apron) return false;
    if (a.key.method == Method::Split) {
        auto x = expandSplit(a), y = expandSplit(b);
        if (x.size() != y.size()) return false;
        for (std::size_t i = 0; i < x.size(); ++i)
            if (x[i].front != y[i].front || x[i].back != y[i].back || x[i].plane != y[i].plane)
                return false;
    } else if (expandValues(a) != expandValues(b)) {
        return false;
    }
    NodeInfo na = expectedNode(a), nb = expectedNode(b);
    return na.minValue == nb.minValue && na.maxValue == nb.maxValue;
}

NodeInfo expectedNode(const Brick& b) {
    NodeInfo n;
    n.flags = NodeInfo::kNodeExists;
    std::uint16_t lo = 65535, hi = 0;
    std::size_t split = 0;
    bool same = true;
    if (b.key.method == Method::Split) {
        auto v = expandSplit(b);
        for (const SplitVoxel& s : v) {
            lo = std::min({lo, s.front, s.back});
            hi = std::max({hi, s.front, s.back});
            split += s.front != s.back;
            same = same && s.front == v[0].front && s.back == v[0].back && s.plane == v[0].plane &&
                   s.front == s.back && s.plane == 0;
        }
    } else {
        auto v = expandValues(b);
        for (std::uint16_t x : v) {
            lo = std::min(lo, x);
            hi = std::max(hi, x);
            same = same && x == v[0];
        }
    }
    if (same) n.flags |= NodeInfo::kNodeUniform;
    n.minValue = lo;
    n.maxValue = hi;
    const std::size_t voxels = std::size_t(b.edge) * b.edge * b.edge;
    if (split > 0) n.splitPercent = std::uint8_t(std::max<std::size_t>(1, (split * 100 + voxels / 2) / voxels));
    return n;
}

VolumeInfo makeVolume(std::array<std::int64_t, 3> dims, int bits) {
    VolumeInfo v;
    v.dims = dims;
    v.spacing = {0.5, 0.75, 1.25};
    v.storedBits = bits;
    v.sourceType = bits == 8 ? VoxelType::UInt8 : VoxelType::Int16;
    v.mapping.slope = bits == 8 ? 1.0 : 0.5;
    v.mapping.intercept = bits == 8 ? 0.0 : -1024.0;
    v.mapping.unit = bits == 8 ? "" : "HU";
    v.name = "test volume";
    return v;
}

DatasetMetadata makeMetadata(const VolumeInfo& volume, int edge) {
    DatasetMetadata m;
    m.volume = volume;
    m.geometry = makeLevelGeometry(volume.dims, edge);
    m.histogram.assign(256, 3);
    m.minStored = 0;
    m.maxStored = volume.maxStored();
    m.build = {{"threshold", 10}, {"threads", 2}};
    return m;
}

TestDataset writeDataset(const std::string& dir, std::array<std::int64_t, 3> dims, int edge,
                         int bits, unsigned seed, bool overwrite) {
    TestDataset t;
    t.dir = dir;
    t.metadata = makeMetadata(makeVolume(dims, bits), edge);
    std::mt19937 rng(seed);
    DatasetWriter writer(dir, overwrite);
    const LevelGeometry& g = t.metadata.geometry;
    const BrickStyle styles[] = {BrickStyle::Random, BrickStyle::Smooth, BrickStyle::Uniform,
                                 BrickStyle::UniformUnflagged, BrickStyle::Narrow};
    int counter = 0;
    for (int m = 0; m < kMethodCount; ++m)
        for (int l = 0; l < g.levelCount; ++l) {
            if (!store::storedLevel(Method(m), l)) continue;
            for (std::uint32_t z = 0; z < g.bricks[l][2]; ++z)
                for (std::uint32_t y = 0; y < g.bricks[l][1]; ++y)
                    for (std::uint32_t x = 0; x < g.bricks[l][0]; ++x) {
                        BrickKey key{Method(m), std::uint8_t(l), x, y, z};
                        Brick b = makeBrick(key, edge, bits, styles[counter++ % 5], rng);
                        writer.putBrick(b);
                        t.bricks[key.pack()] = b;
                    }
        }
    // Linear level 0's nodes: the range over each brick and its one-voxel apron, clamped.
    auto clamp = [](std::int64_t v, std::int64_t n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
    for (std::uint32_t z = 0; z < g.bricks[0][2]; ++z)
        for (std::uint32_t y = 0; y < g.bricks[0][1]; ++y)
            for (std::uint32_t x = 0; x < g.bricks[0][0]; ++x) {
                NodeInfo n;
                n.flags = NodeInfo::kNodeExists;
                std::uint16_t lo = 0xffff, hi = 0;
                for (int k = 0; k < edge + 2; ++k)
                    for (int j = 0; j < edge + 2; ++j)
                        for (int i = 0; i < edge + 2; ++i) {
                            const std::uint16_t v = sourceVoxel(t, clamp(std::int64_t(x) * edge + i - 1, dims[0]),
                                                                clamp(std::int64_t(y) * edge + j - 1, dims[1]),
                                                                clamp(std::int64_t(z) * edge + k - 1, dims[2]));
                            lo = std::min(lo, v);
                            hi = std::max(hi, v);
                        }
                n.minValue = lo;
                n.maxValue = hi;
                if (lo == hi) n.flags |= NodeInfo::kNodeUniform;
                BrickKey key{Method::Linear, 0, x, y, z};
                writer.putNode(key, n);
                t.linearLevelZero[key.pack()] = n;
            }
    writer.commit(t.metadata);
    return t;
}

std::uint16_t levelVoxel(const TestDataset& t, int level, std::int64_t x, std::int64_t y,
                         std::int64_t z) {
    const int e = t.metadata.geometry.brickEdge;
    BrickKey k{Method::Nearest, std::uint8_t(level), std::uint32_t(x / e), std::uint32_t(y / e),
               std::uint32_t(z / e)};
    const Brick& b = t.bricks.at(k.pack());
    if (b.uniform) return b.uniformValue;
    return b.values[std::size_t(((z % e) * e + y % e) * e + x % e)];
}

std::uint16_t sourceVoxel(const TestDataset& t, std::int64_t x, std::int64_t y, std::int64_t z) {
    return levelVoxel(t, 0, x, y, z);
}

Brick withUniformNormals(const TestDataset& t, const Brick& split) {
    Brick out = split;
    if (out.uniform || expectedNode(out).uniform()) return out; // stored as uniform: no voxels
    const int e = out.edge, level = out.key.level;
    const auto& dims = t.metadata.geometry.voxels[std::size_t(level)];
    auto at = [&](std::int64_t x, std::int64_t y, std::int64_t z) {
        auto clamp = [](std::int64_t v, std::int64_t n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
        return float(levelVoxel(t, level, clamp(x, dims[0]), clamp(y, dims[1]), clamp(z, dims[2])));
    };
    for (int k = 0; k < e; ++k)
        for (int j = 0; j < e; ++j)
            for (int i = 0; i < e; ++i) {
                SplitVoxel& v = out.split[std::size_t((k * e + j) * e + i)];
                if (v.front != v.back) continue;
                // The voxel's place in the level (past the volume's end too: there the values
                // are clamped copies, and so are the differences' ends).
                const std::int64_t x = std::int64_t(out.key.x) * e + i;
                const std::int64_t y = std::int64_t(out.key.y) * e + j;
                const std::int64_t z = std::int64_t(out.key.z) * e + k;
                Vec3 g(at(x + 1, y, z) - at(x - 1, y, z), at(x, y + 1, z) - at(x, y - 1, z),
                       at(x, y, z + 1) - at(x, y, z - 1));
                v.plane = encodeUniformNormal(g);
            }
    return out;
}

Brick withNearestApron(const TestDataset& t, const Brick& nearest) {
    Brick out = nearest;
    out.apron = 1;
    const NodeInfo node = expectedNode(nearest);
    if (node.uniform()) { // drawn as its constant: the apron only named
        out.uniform = true;
        out.uniformValue = node.minValue;
        out.values.clear();
        return out;
    }
    const int e = out.edge, s = out.stride(), level = out.key.level;
    const auto& dims = t.metadata.geometry.voxels[std::size_t(level)];
    auto clamp = [](std::int64_t v, std::int64_t n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
    out.values.assign(out.voxelCount(), 0);
    for (int k = -1; k <= e; ++k)
        for (int j = -1; j <= e; ++j)
            for (int i = -1; i <= e; ++i) {
                const std::int64_t x = std::int64_t(out.key.x) * e + i;
                const std::int64_t y = std::int64_t(out.key.y) * e + j;
                const std::int64_t z = std::int64_t(out.key.z) * e + k;
                // the level's voxel there, clamped to the volume (past its end, the last one)
                out.values[std::size_t(((k + 1) * s + (j + 1)) * s + (i + 1))] =
                    levelVoxel(t, level, clamp(x, dims[0]), clamp(y, dims[1]), clamp(z, dims[2]));
            }
    const auto [lo, hi] = std::minmax_element(out.values.begin(), out.values.end());
    out.minValue = *lo;
    out.maxValue = *hi;
    return out;
}

Brick served(const TestDataset& t, const Brick& written) {
    if (written.key.method == Method::Split) return withUniformNormals(t, written);
    if (written.key.method == Method::Nearest) return withNearestApron(t, written);
    return written;
}

std::shared_ptr<BrickStore> openAsStored(const std::string& dir) {
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false;
    return BrickStore::open(dir, options);
}

} // namespace svr::test
