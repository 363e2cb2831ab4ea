#include "store/brick_store.h"

#include <atomic>
#include <future>
#include <optional>
#include <mutex>
#include <unordered_map>

#include "store/bdb_database.h"
#include "store/brick_codec.h"
#include "store/dataset_dir.h"
#include "store/linear_apron.h"
#include "store/db_reader.h"
#include "store/store_format.h"
#include "store/uniform_normals.h"
#include "volume/value_window.h"

namespace svr {

using namespace store;

namespace {

// Cache keys: a counter, not the store's address, so that a store opened where a closed one
// lived never meets the closed one's bricks in a shared cache.

// A read that waited too long for a reader thread: load, not damage, so the brick is not
// remembered as broken and the next request reads it again.
class QueueWaitError : public StoreError {
public:
    using StoreError::StoreError;
};

} // namespace

struct BrickStore::Impl {
    std::string dir;       // as named by the caller, for messages
    fs::path path;         // where it is read from
    StoreOptions options;
    DatasetMetadata metadata;
    std::vector<NodeInfo> nodes[kMethodCount][kMaxLevels];
    std::unique_ptr<DbReader> reader;
    std::uint64_t datasetId = 0; // BrickProvider::datasetId(), this store's key in its cache
    std::shared_ptr<BrickCache> cache; // the shared one, or this store's own

    mutable std::mutex mutex; // in-flight loads, broken bricks, stats; taken before the cache's
    std::unordered_map<std::uint64_t, std::shared_future<BrickPtr>> loading;
    // Bricks that failed to read or decode: answered again without touching Berkeley DB (a
    // damaged page would panic the environment once more).
    std::unordered_map<std::uint64_t, std::string> broken;
    StoreStats stats;

    [[noreturn]] void fail(const std::string& message) const { throw StoreError(dir + ": " + message); }
    [[noreturn]] void failBrick(const BrickKey& key, const std::string& message) const {
        fail("brick " + brickName(key) + ": " + message);
    }

    // One record through the watchdog; nullopt when absent.
    std::optional<Bytes> readRecord(const DbKey& key, const std::string& what) {
        ReadResult r;
        try {
            r = reader->read(key);
        } catch (const QueueTimeout& e) {
            throw QueueWaitError(dir + ": " + what + ": " + e.what());
        } catch (const ReadTimeout& e) {
            fail(what + ": " + e.what());
        }
        if (r.status == ReadResult::Status::NotFound) return std::nullopt;
        if (r.status == ReadResult::Status::Failed)
            fail(what + ": Berkeley DB read failed (damaged database?): " + r.error);
        std::lock_guard<std::mutex> lock(mutex);
        stats.bytesRead += r.data.size();
        return std::move(r.data);
    }

    void loadIndex() {
        std::optional<Bytes> meta = readRecord(metadataDbKey(), "metadata");
        if (!meta) fail("not an svr dataset (bricks.db has no metadata record)");
        try {
            metadata = decodeMetadataRecord(meta->data(), meta->size());
        } catch (const FormatError& e) {
            fail(e.what());
        }
        const LevelGeometry& g = metadata.geometry;
        if (metadata.volume.kind == VolumeKind::Scalar)
            metadata.volume.window = foregroundWindow(metadata.histogram, metadata.minStored,
                                                      metadata.maxStored, metadata.volume.mapping);
        try {
            validate(metadata.volume, dir);
        } catch (const Error& e) {
            throw StoreError(e.what());
        }
        if (!g.sameAs(makeLevelGeometry(metadata.volume.dims, g.brickEdge)))
            fail("metadata geometry does not match the volume's dimensions");
        if (int(metadata.levels.size()) != g.levelCount)
            fail("metadata has " + std::to_string(metadata.levels.size()) + " level summaries for " +
                 std::to_string(g.levelCount) + " levels");
        for (int m = 0; m < kMethodCount; ++m) {
            for (int l = 0; l < g.levelCount; ++l) {
                if (!hasNodeIndex(Method(m), l)) continue;
                const std::string what = std::string("node index of ") + toString(Method(m)) +
                                         " level " + std::to_string(l);
                std::optional<Bytes> rec = readRecord(nodeIndexDbKey(Method(m), l), what);
                if (!rec) fail(what + " is missing");
                try {
                    nodes[m][l] = decodeNodeIndexRecord(rec->data(), rec->size(), Method(m), l,
                                                        g.bricks[l]);
                } catch (const FormatError& e) {
                    fail(what + ": " + e.what());
                }
            }
        }
        // Split level 0 is nearest level 0 (store_format.h).
        nodes[int(Method::Split)][0] = nodes[int(Method::Nearest)][0];
        // Subtree ranges for empty-space skipping.
        for (int m = 0; m < kMethodCount; ++m) fillSubtreeRanges(g, nodes[m]);
    }

    NodeInfo node(const BrickKey& key) const {
        if (unsigned(key.method) >= unsigned(kMethodCount)) return {};
        const LevelGeometry& g = metadata.geometry;
        if (!g.contains(key.level, key.x, key.y, key.z)) return {};
        const auto& b = g.bricks[key.level];
        return nodes[int(key.method)][key.level]
                    [std::size_t((std::int64_t(key.z) * b[1] + key.y) * b[0] + key.x)];
    }

    // Linear level 0: nearest level 0 and the neighbours' apron voxels, each nearest brick read
    // (and checked against its node) through storedNearest(), so neighbouring linear bricks
    // share them in the cache.
    BrickPtr loadLinearLevelZero(const BrickKey& key, const NodeInfo& expected) {
        Brick brick = linearFromNearest(metadata.geometry, key,
                                        [this](const BrickKey& k) { return storedNearest(k); });
        if (brick.uniform != expected.uniform() || brick.minValue != expected.minValue ||
            brick.maxValue != expected.maxValue)
            failBrick(key, "brick disagrees with the node index (damaged database)");
        return std::make_shared<const Brick>(std::move(brick));
    }

    // Uniform voxels get the level's gradient (uniform_normals.h) from nearest's bricks of the
    // same level, read through storedNearest() so that neighbours share them in the cache. A
    // neighbour that is absent or damaged lends no apron; without the brick's own nearest values
    // its uniform voxels stay unlit. Neither fails the brick, whose own data is intact; a read that
    // only waited too long in the queue does, so that no unlit copy is cached for good.
    void addShadingNormals(Brick& split) {
        BrickKey own = split.key;
        own.method = Method::Nearest;
        auto nearestAt = [this](const BrickKey& k) { return neighbourNearest(k); };
        if (!nearestAt(own)) return;
        addUniformNormals(split, nearestWithApron(metadata.geometry, own, nearestAt));
    }

    // A nearest brick as stored, to lend its voxels to a neighbour's apron or normals: null
    // when absent or damaged (it lends nothing); a read that only waited too long in the queue
    // is rethrown, so that no brick built without it is cached for good.
    BrickPtr neighbourNearest(const BrickKey& k) {
        if (!node(k).exists()) return nullptr;
        try {
            return storedNearest(k);
        } catch (const QueueWaitError&) {
            throw;
        } catch (const StoreError&) {
            return nullptr;
        }
    }

    // A nearest brick as drawn (StoreOptions::nearestApron): the stored brick, whose damage
    // fails it, with the one-voxel apron its neighbours lend (their damage does not).
    BrickPtr loadNearestWithApron(const BrickKey& key) {
        BrickPtr own = storedNearest(key);
        if (own->uniform || node(key).uniform()) { // drawn as the constant it is: no apron read
            Brick b;
            b.key = key;
            b.edge = own->edge;
            b.apron = 1; // as every nearest brick of this store, so that a frame's agree
            b.uniform = true;
            b.uniformValue = b.minValue = b.maxValue = own->uniform ? own->uniformValue : node(key).minValue;
            return std::make_shared<const Brick>(std::move(b));
        }
        return std::make_shared<const Brick>(
            nearestWithApron(metadata.geometry, key, [&](const BrickKey& k) {
                return k == key ? own : neighbourNearest(k);
            }));
    }

    BrickPtr load(const BrickKey& key, const NodeInfo& expected, bool asStored) {
        if (key.method == Method::Linear && key.level == 0) return loadLinearLevelZero(key, expected);
        if (key.method == Method::Nearest && options.nearestApron && !asStored)
            return loadNearestWithApron(key);
        BrickKey readKey = key;
        if (!storedLevel(key.method, key.level)) readKey.method = Method::Nearest;
        std::optional<Bytes> record = readRecord(brickDbKey(readKey), "brick " + brickName(key));
        if (!record) failBrick(key, "missing from bricks.db although the node index lists it");
        Brick brick;
        try {
            brick = decodeBrick(record->data(), record->size(), readKey);
        } catch (const FormatError& e) {
            failBrick(key, std::string(e.what()) + " (damaged database)");
        }
        if (brick.edge != metadata.geometry.brickEdge)
            failBrick(key, "edge " + std::to_string(brick.edge) + " differs from the dataset's");
        NodeInfo got = nodeInfoOf(brick);
        if (readKey.method != key.method) {
            brick = splitFromNearest(brick);
            got.splitPercent = 0;
        }
        if (got.flags != expected.flags || got.minValue != expected.minValue ||
            got.maxValue != expected.maxValue || got.splitPercent != expected.splitPercent)
            failBrick(key, "brick disagrees with the node index (damaged database)");
        if (key.method == Method::Split && !brick.uniform && options.shadingNormals)
            addShadingNormals(brick);
        return std::make_shared<const Brick>(std::move(brick));
    }

    BrickPtr brick(const BrickKey& key) { return fetch(key, false); }

    // A nearest brick as stored, for what is made from it (aprons, normals). With nearest
    // served with an apron, it is cached under method code 3, which no BrickKey has, so that
    // the two forms of one brick never meet in the cache.
    BrickPtr storedNearest(const BrickKey& key) { return fetch(key, true); }

    BrickPtr fetch(const BrickKey& key, bool asStored) {
        if (unsigned(key.method) >= unsigned(kMethodCount)) fail("brick with an unknown method");
        if (!metadata.geometry.contains(key.level, key.x, key.y, key.z))
            failBrick(key, "outside the dataset's geometry");
        const NodeInfo expected = node(key);
        if (!expected.exists()) failBrick(key, "not in the dataset (the node index has no such brick)");
        if (reader->failed())
            fail("too many reads did not finish in time; the dataset is closed (open it again)");
        const bool ownCode = asStored && key.method == Method::Nearest && options.nearestApron;
        const std::uint64_t packed = ownCode ? key.pack() | (3ull << 62) : key.pack();
        std::promise<BrickPtr> promise;
        {
            std::unique_lock<std::mutex> lock(mutex);
            // The counts are the caller's requests: what a brick is made from (its neighbours'
            // apron and normals) is looked up through here too, and is not counted.
            const bool counted = !asStored;
            if (BrickPtr hit = cache->find(datasetId, packed)) {
                if (counted) ++stats.cacheHits;
                return hit;
            }
            auto bad = broken.find(packed);
            if (bad != broken.end()) throw StoreError(bad->second);
            auto pending = loading.find(packed);
            if (pending != loading.end()) {
                if (counted) ++stats.joins;
                std::shared_future<BrickPtr> wait = pending->second;
                lock.unlock();
                return wait.get(); // the loader is under the watchdog, so this ends
            }
            if (counted) ++stats.cacheMisses;
            loading.emplace(packed, promise.get_future().share());
        }
        BrickPtr result;
        try {
            result = load(key, expected, asStored);
        } catch (const QueueWaitError&) {
            std::lock_guard<std::mutex> lock(mutex);
            loading.erase(packed);
            promise.set_exception(std::current_exception());
            throw;
        } catch (const StoreError& e) {
            // A timed-out read is remembered too: it would hang a reader thread every frame.
            std::lock_guard<std::mutex> lock(mutex);
            if (!reader->failed()) broken.emplace(packed, e.what());
            loading.erase(packed);
            promise.set_exception(std::current_exception());
            throw;
        } catch (...) {
            std::lock_guard<std::mutex> lock(mutex);
            loading.erase(packed);
            promise.set_exception(std::current_exception());
            throw;
        }
        std::lock_guard<std::mutex> lock(mutex);
        cache->insert(datasetId, packed, result);
        loading.erase(packed);
        promise.set_value(result);
        return result;
    }
};

BrickStore::BrickStore() : mImpl(std::make_unique<Impl>()) {}

BrickStore::~BrickStore() {
    // A shared cache outlives the store: its bricks would only take budget from the others.
    if (mImpl->cache) mImpl->cache->eraseDataset(mImpl->datasetId);
}

std::shared_ptr<BrickStore> BrickStore::open(const std::string& dir, StoreOptions options) {
    std::shared_ptr<BrickStore> store(new BrickStore());
    Impl& s = *store->mImpl;
    s.datasetId = store->datasetId();
    s.dir = dir;
    s.options = std::move(options);
    s.path = datasetPath(dir);
    std::error_code ec;
    if (!fs::exists(s.path, ec)) {
        // An interrupted replacement may have left the dataset aside (docs/FORMAT.md).
        std::optional<fs::path> restored = restoreAside(s.path);
        if (!restored) s.fail("no dataset here (the folder does not exist)");
        s.path = *restored;
    }
    if (!fs::is_directory(s.path, ec)) s.fail("not an svr dataset (not a folder)");
    if (!fs::is_regular_file(s.path / kDatabaseFile, ec))
        s.fail(std::string("not an svr dataset (no ") + kDatabaseFile + ")");
    s.cache = s.options.cache ? s.options.cache
                              : std::make_shared<BrickCache>(s.options.cacheBytes);
    DbReader::Options ro;
    ro.threads = s.options.readerThreads;
    ro.timeoutMs = s.options.readTimeoutMs;
    ro.queueTimeoutMs = s.options.queueTimeoutMs;
    ro.cacheBytes = s.options.dbCacheBytes;
    ro.maxReopens = s.options.maxReopens;
    ro.scanPages = s.options.scanPages;
    ro.beforeRead = s.options.beforeRead;
    try {
        s.reader = std::make_unique<DbReader>(s.path, ro);
    } catch (const std::exception& e) {
        s.fail(std::string("not a readable svr dataset: ") + e.what());
    }
    s.loadIndex();
    return store;
}

const DatasetMetadata& BrickStore::metadata() const { return mImpl->metadata; }
const VolumeInfo& BrickStore::volume() const { return mImpl->metadata.volume; }
const LevelGeometry& BrickStore::geometry() const { return mImpl->metadata.geometry; }
NodeInfo BrickStore::node(const BrickKey& key) const { return mImpl->node(key); }
BrickPtr BrickStore::brick(const BrickKey& key) { return mImpl->brick(key); }
const std::string& BrickStore::dir() const { return mImpl->dir; }
bool BrickStore::failed() const { return mImpl->reader->failed(); }

StoreStats BrickStore::stats() const {
    std::lock_guard<std::mutex> lock(mImpl->mutex);
    StoreStats s = mImpl->stats;
    s.bytesCached = mImpl->cache->bytes();
    s.reopens = mImpl->reader->reopens();
    s.timeouts = mImpl->reader->timeouts();
    s.queueTimeouts = mImpl->reader->queueTimeouts();
    return s;
}

} // namespace svr
