#include "store/dataset_verify.h"

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <mutex>

#include "core/thread_pool.h"
#include "store/bdb_database.h"
#include "store/brick_store.h"

namespace svr {

namespace {

std::string describe(const BrickKey& k) {
    return std::string(toString(k.method)) + " L" + std::to_string(int(k.level)) + " (" +
           std::to_string(k.x) + "," + std::to_string(k.y) + "," + std::to_string(k.z) + ")";
}

} // namespace

VerifyReport verifyDataset(const std::string& dir, unsigned threads,
                           const std::function<void(std::int64_t, std::int64_t)>& progress) {
    VerifyReport report;
    if (!std::filesystem::is_directory(dir)) {
        report.metadataProblem = "'" + dir + "' is not a folder";
        return report;
    }
    try {
        std::string message;
        if (store::BdbDatabase::verifyFile(dir, message) != 0)
            report.databaseProblem = message.empty() ? "Db::verify failed" : message;
    } catch (const std::exception& e) {
        report.databaseProblem = e.what();
    }
    std::shared_ptr<BrickStore> store;
    try {
        StoreOptions options;
        options.cacheBytes = 0; // every brick is read from the file, none kept
        options.shadingNormals = options.nearestApron = false; // each brick as stored, neighbours not read
        store = BrickStore::open(dir, options);
    } catch (const std::exception& e) {
        report.metadataProblem = e.what();
        return report;
    }
    // Every brick the node index names, in key order (the file's order: sequential reads).
    std::vector<BrickKey> keys;
    const LevelGeometry& g = store->geometry();
    for (int m = 0; m < kMethodCount; ++m)
        for (int level = 0; level < g.levelCount; ++level)
            for (std::int64_t z = 0; z < g.bricks[level][2]; ++z)
                for (std::int64_t y = 0; y < g.bricks[level][1]; ++y)
                    for (std::int64_t x = 0; x < g.bricks[level][0]; ++x) {
                        BrickKey k;
                        k.method = Method(m);
                        k.level = std::uint8_t(level);
                        k.x = std::uint32_t(x);
                        k.y = std::uint32_t(y);
                        k.z = std::uint32_t(z);
                        const NodeInfo n = store->node(k);
                        if (!n.exists()) continue;
                        keys.push_back(k);
                        report.uniformBricks += n.uniform();
                    }
    std::sort(keys.begin(), keys.end(),
              [](const BrickKey& a, const BrickKey& b) { return a.pack() < b.pack(); });
    report.bricks = std::int64_t(keys.size());
    std::atomic<std::int64_t> done{0}, checked{0};
    std::atomic<std::uint64_t> bytes{0};
    std::mutex mutex;
    ThreadPool pool(threads);
    pool.parallelFor(std::int64_t(keys.size()), [&](std::int64_t i) {
        const BrickKey& k = keys[std::size_t(i)];
        try {
            BrickPtr b = store->brick(k);
            ++checked;
            bytes += b ? b->payloadBytes() : 0;
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mutex);
            ++report.brokenCount;
            if (report.broken.size() < VerifyReport::kMaxListed)
                report.broken.push_back({describe(k), e.what()});
        }
        const std::int64_t n = ++done;
        if (progress) progress(n, std::int64_t(keys.size()));
    }, 64);
    report.checked = checked.load();
    report.payloadBytes = bytes.load();
    return report;
}

} // namespace svr
