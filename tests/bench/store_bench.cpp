// Brick store throughput on an analytic CT-like scene (air, soft tissue, a bone shell, a brain,
// noise): split bricks with a mix of uniform and split voxels, nearest and linear bricks.
// Prints write MB/s, compression, cold reads (cache off), cached reads, and a comparison of
// payload layouts on representative bricks. Usage:
//   store_bench [--size 320] [--edge 32] [--bits 16] [--page-size 8192] [--dir /tmp/...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <lzo/lzo1x.h>
#include <unistd.h>

#include "core/hash.h"
#include "core/args.h"
#include "core/error.h"
#include "store/brick_codec.h"
#include "store/brick_store.h"

namespace {

using namespace svr;
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point a, Clock::time_point b) {
    return std::chrono::duration<double>(b - a).count();
}

std::uint32_t hash(std::uint32_t x) { return mix32(x); }

// Nested spheres in level-0 voxel units: outside -> 0 air, skin/soft tissue, bone shell, brain.
struct Scene {
    double size;
    int bits;
    static constexpr int kShells = 4;
    double radius[kShells];
    double value[kShells + 1]; // value[i]: between shell i-1 and i; value[0] outside

    Scene(double s, int b) : size(s), bits(b) {
        const double r[kShells] = {0.46, 0.40, 0.36, 0.12};
        const double v16[kShells + 1] = {0, 1064, 2800, 1100, 1400}; // stored values, 16-bit
        for (int i = 0; i < kShells; ++i) radius[i] = r[i] * s;
        for (int i = 0; i <= kShells; ++i) value[i] = bits == 8 ? v16[i] / 12 : v16[i];
    }
    Vec3 centre(int i) const {
        return i == 3 ? Vec3(float(size * 0.62), float(size * 0.45), float(size * 0.5))
                      : Vec3(float(size / 2), float(size / 2), float(size / 2));
    }
    int region(Vec3 p) const {
        int r = 0;
        for (int i = 0; i < kShells; ++i)
            if (length(p - centre(i)) < radius[i]) r = i + 1;
        return r;
    }
    std::uint16_t noisy(double v, std::uint32_t seed, double amplitude) const {
        if (v == value[0]) return std::uint16_t(v); // air outside the scan is one value
        double n = (double(hash(seed) % 2001) / 1000.0 - 1.0) * amplitude;
        double top = bits == 8 ? 255 : 65535;
        return std::uint16_t(std::clamp(std::round(v + n), 0.0, top));
    }
    double noiseAt(int level) const { return (bits == 8 ? 2.0 : 12.0) / std::pow(2.0, 1.5 * level); }
};

std::uint32_t seedOf(int level, std::int64_t x, std::int64_t y, std::int64_t z) {
    return hash(std::uint32_t(x * 73856093 ^ y * 19349663 ^ z * 83492791 ^ level * 2654435761u));
}

Brick valueBrick(const Scene& s, const LevelGeometry& g, BrickKey key) {
    Brick b;
    b.key = key;
    b.edge = g.brickEdge;
    b.apron = key.method == Method::Linear ? 1 : 0;
    const int st = b.stride();
    const double h = std::pow(2.0, key.level);
    const auto& dims = g.voxels[key.level];
    b.values.resize(b.voxelCount());
    for (int k = 0; k < st; ++k)
        for (int j = 0; j < st; ++j)
            for (int i = 0; i < st; ++i) {
                // Clamp to the level's voxels (the apron and the volume's end repeat the edge).
                std::int64_t x = std::clamp<std::int64_t>(key.x * b.edge + i - b.apron, 0, dims[0] - 1);
                std::int64_t y = std::clamp<std::int64_t>(key.y * b.edge + j - b.apron, 0, dims[1] - 1);
                std::int64_t z = std::clamp<std::int64_t>(key.z * b.edge + k - b.apron, 0, dims[2] - 1);
                Vec3 p(float((double(x) + 0.5) * h), float((double(y) + 0.5) * h), float((double(z) + 0.5) * h));
                b.values[std::size_t((k * st + j) * st + i)] =
                    s.noisy(s.value[s.region(p)], seedOf(key.level, x, y, z), s.noiseAt(key.level));
            }
    return b;
}

// Split voxels: where a sphere crosses the voxel, F inside and B outside with the radial plane;
// elsewhere uniform with the region's (fitted, so nearly noise-free) value.
Brick splitBrick(const Scene& s, const LevelGeometry& g, BrickKey key) {
    Brick b;
    b.key = key;
    b.edge = g.brickEdge;
    const int e = b.edge;
    const double h = std::pow(2.0, key.level);
    const auto& dims = g.voxels[key.level];
    b.split.resize(b.voxelCount());
    for (int k = 0; k < e; ++k)
        for (int j = 0; j < e; ++j)
            for (int i = 0; i < e; ++i) {
                std::int64_t x = std::min<std::int64_t>(key.x * e + i, dims[0] - 1);
                std::int64_t y = std::min<std::int64_t>(key.y * e + j, dims[1] - 1);
                std::int64_t z = std::min<std::int64_t>(key.z * e + k, dims[2] - 1);
                Vec3 c(float((double(x) + 0.5) * h), float((double(y) + 0.5) * h), float((double(z) + 0.5) * h));
                std::uint32_t seed = seedOf(key.level + 20, x, y, z);
                int best = -1;
                double bestDist = 0.87 * h;
                for (int sh = 0; sh < Scene::kShells; ++sh) {
                    double d = double(length(c - s.centre(sh))) - s.radius[sh];
                    if (std::fabs(d) < bestDist) {
                        bestDist = std::fabs(d);
                        best = sh;
                    }
                }
                SplitVoxel& v = b.split[std::size_t((k * e + j) * e + i)];
                if (best < 0) {
                    v = makeUniformVoxel(s.noisy(s.value[s.region(c)], seed, s.noiseAt(key.level + 2)));
                    continue;
                }
                Vec3 out = normalize(c - s.centre(best));
                double dist = double(length(c - s.centre(best))) - s.radius[best];
                Vec3 p = c - out * float(dist); // on the sphere
                int inside = s.region(p - out * 0.01f), outside = s.region(p + out * 0.01f);
                std::uint16_t f = s.noisy(s.value[inside], seed, 2), bk = s.noisy(s.value[outside], seed + 1, 2);
                v = makeSplitVoxel(f, bk, out * -1.f, float(dist / h));
                if (v.front == v.back) v = makeUniformVoxel(f);
            }
    return b;
}

Brick makeBrick(const Scene& s, const LevelGeometry& g, BrickKey key) {
    return key.method == Method::Split ? splitBrick(s, g, key) : valueBrick(s, g, key);
}

std::vector<BrickKey> allKeys(const LevelGeometry& g) {
    std::vector<BrickKey> keys;
    for (int m = 0; m < kMethodCount; ++m)
        for (int l = 0; l < g.levelCount; ++l) {
            if (m == 0 && l == 0) continue;
            for (std::uint32_t z = 0; z < g.bricks[l][2]; ++z)
                for (std::uint32_t y = 0; y < g.bricks[l][1]; ++y)
                    for (std::uint32_t x = 0; x < g.bricks[l][0]; ++x)
                        keys.push_back({Method(m), std::uint8_t(l), x, y, z});
        }
    return keys;
}

std::size_t lzoSize(const std::vector<std::uint8_t>& in) {
    static std::vector<lzo_align_t> work((LZO1X_1_MEM_COMPRESS + sizeof(lzo_align_t)) / sizeof(lzo_align_t));
    std::vector<std::uint8_t> out(in.size() + in.size() / 16 + 67);
    lzo_uint n = 0;
    lzo1x_1_compress(in.data(), lzo_uint(in.size()), out.data(), &n, work.data());
    return n;
}

// The alternatives the chosen layout is measured against.
std::vector<std::uint8_t> aosLayout(const Brick& b) {
    std::vector<std::uint8_t> out;
    if (b.key.method == Method::Split) {
        out.resize(b.split.size() * 8);
        std::memcpy(out.data(), b.split.data(), out.size());
    } else {
        out.resize(b.values.size() * 2);
        std::memcpy(out.data(), b.values.data(), out.size());
    }
    return out;
}

std::vector<std::uint8_t> fullPlanesLayout(const Brick& b) {
    std::vector<std::uint8_t> out;
    auto put16 = [&](std::uint16_t v) {
        out.push_back(std::uint8_t(v));
        out.push_back(std::uint8_t(v >> 8));
    };
    if (b.key.method == Method::Split) {
        for (auto& v : b.split) put16(v.front);
        for (auto& v : b.split) put16(v.back);
        for (auto& v : b.split)
            for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v.plane >> (8 * i)));
    } else {
        for (auto v : b.values) put16(v);
    }
    return out;
}

// The chosen layout's content (F of every voxel, split mask, B and plane of split voxels) with
// plain little-endian words instead of byte planes.
std::vector<std::uint8_t> compactWordsLayout(const Brick& b) {
    if (b.key.method != Method::Split) return aosLayout(b);
    std::vector<std::uint8_t> out, mask((b.split.size() + 7) / 8, 0), rest;
    for (std::size_t i = 0; i < b.split.size(); ++i) {
        const SplitVoxel& v = b.split[i];
        out.push_back(std::uint8_t(v.front));
        out.push_back(std::uint8_t(v.front >> 8));
        if (v.front != v.back || v.plane != 0) {
            mask[i / 8] = std::uint8_t(mask[i / 8] | (1u << (i % 8)));
            rest.push_back(std::uint8_t(v.back));
            rest.push_back(std::uint8_t(v.back >> 8));
            for (int k = 0; k < 4; ++k) rest.push_back(std::uint8_t(v.plane >> (8 * k)));
        }
    }
    out.insert(out.end(), mask.begin(), mask.end());
    out.insert(out.end(), rest.begin(), rest.end());
    return out;
}

void layoutTable(const Scene& s, const LevelGeometry& g) {
    struct Sample {
        const char* what;
        BrickKey key;
    };
    const auto& b1 = g.bricks[1];
    std::vector<Sample> samples = {
        {"split L1, surface-crossing", {Method::Split, 1, std::uint32_t(b1[0] / 2), std::uint32_t(b1[1] / 2), 0}},
        {"split L1, centre", {Method::Split, 1, std::uint32_t(b1[0] / 2), std::uint32_t(b1[1] / 2), std::uint32_t(b1[2] / 2)}},
        {"split L2", {Method::Split, 2, 0, 0, 0}},
        {"nearest L0, skin/bone", {Method::Nearest, 0, 1, std::uint32_t(g.bricks[0][1] / 2), std::uint32_t(g.bricks[0][2] / 2)}},
        {"nearest L0, brain", {Method::Nearest, 0, std::uint32_t(g.bricks[0][0] / 2), std::uint32_t(g.bricks[0][1] / 2), std::uint32_t(g.bricks[0][2] / 2)}},
        {"linear L1, boundary", {Method::Linear, 1, 0, std::uint32_t(b1[1] / 2), std::uint32_t(b1[2] / 2)}},
    };
    std::printf("\npayload layouts, LZO1X-1 compressed bytes (raw bytes in brackets)\n");
    std::printf("%-28s %6s %16s %16s %16s %16s\n", "brick", "split%", "interleaved", "full planes",
                "compact words", "chosen");
    for (const Sample& smp : samples) {
        Brick b = makeBrick(s, g, smp.key);
        store::EncodedBrick e = store::encodeBrick(b);
        auto a = aosLayout(b), f = fullPlanesLayout(b), w = compactWordsLayout(b);
        char ca[32], cf[32], cc[32], cw[32];
        std::snprintf(cw, sizeof cw, "%zu (%zu)", lzoSize(w), w.size());
        std::snprintf(ca, sizeof ca, "%zu (%zu)", lzoSize(a), a.size());
        std::snprintf(cf, sizeof cf, "%zu (%zu)", lzoSize(f), f.size());
        std::snprintf(cc, sizeof cc, "%zu (%u)", e.record.size() - store::kBrickHeaderSize, e.decodedBytes);
        std::printf("%-28s %6d %16s %16s %16s %16s\n", smp.what, e.node.splitPercent, ca, cf, cw, cc);
    }
}

} // namespace

int main(int argc, char** argv) {
    try {
        Args args(argc, argv);
        args.allowOnly({"size", "edge", "bits", "page-size", "dir"});
        const std::int64_t size = args.integer("size", 320);
        const int edge = int(args.integer("edge", 32));
        const int bits = int(args.integer("bits", 16));
        WriterOptions wo;
        wo.pageSize = std::uint32_t(args.integer("page-size", 8192));
        const std::string dir = args.str("dir", (std::filesystem::temp_directory_path() /
                                                 ("svr-store-bench-" + std::to_string(getpid()))).string());

        Scene scene(double(size), bits);
        VolumeInfo v;
        v.dims = {size, size, size};
        v.storedBits = bits;
        v.sourceType = bits == 8 ? VoxelType::UInt8 : VoxelType::UInt16;
        DatasetMetadata meta;
        meta.volume = v;
        meta.geometry = makeLevelGeometry(v.dims, edge);
        const LevelGeometry& g = meta.geometry;
        std::vector<BrickKey> keys = allKeys(g);

        std::printf("store_bench: %lld^3 %d-bit scene, %d^3 bricks, %zu bricks, page size %u\n",
                    (long long)size, bits, edge, keys.size(), wo.pageSize);
        double putSeconds = 0, decodedBytes = 0;
        // Whole-dataset layout totals for the wide (16-bit range) bricks.
        double wideInterleaved = 0, widePlanes = 0, splitWords = 0, splitPlanes = 0;
        int wideCount = 0, splitCount = 0;
        auto t0 = Clock::now();
        {
            DatasetWriter writer(dir, true, wo);
            for (const BrickKey& k : keys) {
                Brick b = makeBrick(scene, g, k);
                decodedBytes += double(b.payloadBytes());
                auto p0 = Clock::now();
                writer.putBrick(b);
                putSeconds += seconds(p0, Clock::now());
                store::EncodedBrick e = store::encodeBrick(b);
                double chosen = double(e.record.size() - store::kBrickHeaderSize);
                if (e.encoding == store::BrickEncoding::Values16) {
                    wideInterleaved += double(lzoSize(aosLayout(b)));
                    widePlanes += chosen;
                    ++wideCount;
                } else if (e.encoding == store::BrickEncoding::Split16 ||
                           e.encoding == store::BrickEncoding::Split8) {
                    splitWords += double(lzoSize(compactWordsLayout(b)));
                    splitPlanes += chosen;
                    ++splitCount;
                }
            }
            auto c0 = Clock::now();
            writer.commit(meta);
            double commitSeconds = seconds(c0, Clock::now());
            std::printf("generate+write %.2f s, putBrick %.2f s, commit (index, verify, fsync, rename) %.2f s\n",
                        seconds(t0, Clock::now()), putSeconds, commitSeconds);
        }
        auto store0 = BrickStore::open(dir);
        const DatasetMetadata& m = store0->metadata();
        double stored = 0;
        std::int64_t uniform = 0;
        for (const LevelSummary& l : m.levels) {
            for (auto bytes : l.storedBytes) stored += double(bytes);
            uniform += l.uniformBricks;
        }
        double fileBytes = double(std::filesystem::file_size(std::filesystem::path(dir) / "bricks.db"));
        store0.reset();

        // Cold: cache off, random order; Berkeley DB's own cache small, the OS page cache warm.
        std::mt19937 rng(1);
        std::vector<BrickKey> order = keys;
        std::shuffle(order.begin(), order.end(), rng);
        StoreOptions cold;
        cold.cacheBytes = 0;
        auto coldStore = BrickStore::open(dir, cold);
        auto r0 = Clock::now();
        double readDecoded = 0;
        for (const BrickKey& k : order) readDecoded += double(coldStore->brick(k)->payloadBytes());
        double coldSeconds = seconds(r0, Clock::now());
        double coldCompressed = double(coldStore->stats().bytesRead);

        StoreOptions warm;
        warm.cacheBytes = 4ull << 30;
        auto warmStore = BrickStore::open(dir, warm);
        for (const BrickKey& k : order) warmStore->brick(k);
        auto w0 = Clock::now();
        const int rounds = 5;
        for (int r = 0; r < rounds; ++r)
            for (const BrickKey& k : order) warmStore->brick(k);
        double warmSeconds = seconds(w0, Clock::now());

        const double mb = 1024.0 * 1024.0;
        std::printf("\n%-40s %14s\n", "measure", "value");
        std::printf("%-40s %14zu\n", "bricks (split L0 served from nearest)", keys.size());
        std::printf("%-40s %14lld\n", "uniform split/nearest-L0 bricks", (long long)uniform);
        std::printf("%-40s %14.1f\n", "decoded MB", decodedBytes / mb);
        std::printf("%-40s %14.1f\n", "stored records MB", stored / mb);
        std::printf("%-40s %14.1f\n", "bricks.db MB", fileBytes / mb);
        std::printf("%-40s %14.2f\n", "compression ratio (decoded / records)", decodedBytes / stored);
        std::printf("%-40s %14.2f\n", "file overhead (file / records)", fileBytes / stored);
        std::printf("%-40s %14.1f\n", "write MB/s (decoded, putBrick, 1 thread)", decodedBytes / mb / putSeconds);
        std::printf("%-40s %14.0f\n", "cold read bricks/s (cache off)", double(order.size()) / coldSeconds);
        std::printf("%-40s %14.1f\n", "cold read MB/s decoded", readDecoded / mb / coldSeconds);
        std::printf("%-40s %14.1f\n", "cold read MB/s from the database", coldCompressed / mb / coldSeconds);
        std::printf("%-40s %14.0f\n", "cached read bricks/s", double(order.size()) * rounds / warmSeconds);
        layoutTable(scene, g);
        std::printf("\nall %d wide value bricks: interleaved u16 %.1f MB, byte planes (chosen) %.1f MB\n",
                    wideCount, wideInterleaved / mb, widePlanes / mb);
        std::printf("all %d split bricks: compact LE words %.1f MB, compact byte planes (chosen) %.1f MB\n",
                    splitCount, splitWords / mb, splitPlanes / mb);
        coldStore.reset();
        warmStore.reset();
        std::filesystem::remove_all(dir);
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "store_bench: %s\n", e.what());
        return 1;
    }
}
