// The split-voxel octree database on Berkeley DB 5.3: a writer that builds a dataset atomically
// and a read-only store that serves decoded bricks to the renderer and the server.
// Byte-level format: docs/FORMAT.md.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "core/error.h"
#include "octree/brick_provider.h"
#include "store/brick_cache.h"
#include "store/dataset_metadata.h"

namespace svr {

// Corruption, a wrong format version, a missing dataset: always this, never a crash.
class StoreError : public Error {
public:
    using Error::Error;
};

// Builds a dataset in `<dir>.tmp-<pid>`; commit() verifies it, fsyncs and renames it to `dir`.
// Destroyed without commit() (an exception, a failed build) it removes the temporary directory,
// so a failed build leaves no dataset; kill -9 leaves only a *.tmp-* folder that the next build
// of the same `dir` removes. An existing `dir` is replaced only with overwrite, and only at the
// rename, so an interrupted rebuild keeps the previous dataset.
struct WriterOptions {
    std::uint32_t pageSize = 4096;        // Berkeley DB page size (docs/FORMAT.md says why)
    std::uint64_t dbCacheBytes = 8ull << 20; // Berkeley DB cache while building
    bool verify = true;                   // commit() reads every record back and compares it
    // Also run Berkeley DB's own structure check (Db::verify) at commit. The read-back already
    // reads every page through its checksum and compares every record with what was written,
    // so this is off by default: it cost 0.9 s of a 7 s build of a 100 MB volume.
    bool structureCheck = false;
    // A thread that writes Berkeley DB's dirty pages out beside the puts (DatasetWriter), so
    // that puts from many threads do not wait on each other's page writes.
    bool trickle = true;
    unsigned verifyThreads = 2; // cursors reading the file back at commit, each over a key range
};

class DatasetWriter {
public:
    DatasetWriter(const std::string& dir, bool overwrite);
    DatasetWriter(const std::string& dir, bool overwrite, WriterOptions options);
    ~DatasetWriter();
    DatasetWriter(const DatasetWriter&) = delete;
    DatasetWriter& operator=(const DatasetWriter&) = delete;

    // Thread-safe. Encodes, LZO-compresses and checksums the brick; a uniform brick is stored as
    // its value only. Also records the brick's NodeInfo for the node index.
    void putBrick(const Brick& brick);
    // Thread-safe. The node of a brick that has no record (linear level 0, which the store
    // assembles from nearest level 0): its exact range, the apron included.
    void putNode(const BrickKey& key, const NodeInfo& node);

    // Writes metadata, node index, verifies every record, fsyncs and renames into place.
    // `metadata.levels[*].storedBytes` and brick counts are filled in from what was written.
    void commit(DatasetMetadata metadata);

    std::uint64_t bytesWritten() const; // compressed payload bytes so far
    std::uint64_t bricksWritten() const;
    // Seconds the puts so far spent storing in Berkeley DB, which they do one at a time.
    double storeSeconds() const;
    const std::string& temporaryDir() const; // where the dataset is being built

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

// Bytes the files of a dataset directory occupy (what a user's disk pays for it).
std::uint64_t datasetDiskBytes(const std::string& dir);

struct StoreOptions {
    std::uint64_t cacheBytes = 512ull << 20; // private cache of decoded bricks; 0 disables it
    // A cache shared with other stores (one budget for many datasets); when set, cacheBytes is
    // ignored and this store keeps its bricks there.
    std::shared_ptr<BrickCache> cache;
    // Watchdog on one Berkeley DB read, from the moment a reader thread starts it. A read past
    // it fails alone; its thread is abandoned and replaced (docs/FORMAT.md, "Watchdog").
    int readTimeoutMs = 5000;
    // Longest wait for a reader thread to start a read; past it that read fails (load, the
    // store stays usable). Generous: a queue of slow reads is not a fault.
    int queueTimeoutMs = 60000;
    int readerThreads = 4; // threads that perform the Berkeley DB reads
    // Reopens after DB_RUNRECOVERY before the store gives up (each leaks the pages Berkeley DB
    // had cached in the panicked environment; docs/FORMAT.md).
    int maxReopens = 32;
    std::uint64_t dbCacheBytes = 16ull << 20; // Berkeley DB's own page cache (per process)
    // Also read every page of bricks.db at open (one sequential read of the whole file) and
    // refuse the dataset there, rather than at the first read, if one is zeroed or misplaced.
    // Off: the page guard checks the pages each read touches (docs/FORMAT.md, "Zero pages").
    bool scanPages = false;
    // Serve split bricks with their uniform voxels' shading normals (store/uniform_normals.h),
    // read from nearest's bricks of the same level. Off: split bricks exactly as stored, for
    // checks of the database itself (verify, the storage layer's tests).
    bool shadingNormals = true;
    // Serve nearest bricks with a one-voxel apron taken from their neighbours on the same level
    // (store/linear_apron.h), so that nearest's central differences cross brick borders as
    // split's uniform normals and linear's samples do. Off: nearest bricks as stored (apron 0).
    bool nearestApron = true;
    // Fault injection for tests: called on the reader thread before each database read.
    std::function<void(std::uint64_t packedKey)> beforeRead;
};

struct StoreStats {
    // This store's brick() calls, answered from the cache or read; the neighbours a brick's
    // apron and normals are made from are looked up too, and not counted. bytesRead counts
    // every read.
    std::uint64_t cacheHits = 0, cacheMisses = 0;
    std::uint64_t bytesRead = 0;    // compressed bytes read from the database
    std::uint64_t bytesCached = 0;  // decoded bytes in the cache now (a shared cache: all stores')
    std::uint64_t reopens = 0;      // environment reopened after DB_RUNRECOVERY
    std::uint64_t joins = 0;        // brick() calls that waited for another thread's read of the key
    std::uint64_t timeouts = 0;     // reads abandoned by the watchdog (each failed alone)
    std::uint64_t queueTimeouts = 0; // reads refused after queueTimeoutMs waiting for a thread
};

class BrickStore : public BrickProvider {
public:
    // Opens a dataset read-only; checks the format version and the metadata checksum.
    static std::shared_ptr<BrickStore> open(const std::string& dir, StoreOptions options = {});
    ~BrickStore() override;

    const DatasetMetadata& metadata() const;
    const VolumeInfo& volume() const override;
    const LevelGeometry& geometry() const override;
    NodeInfo node(const BrickKey& key) const override;
    BrickPtr brick(const BrickKey& key) override;
    StoreStats stats() const;
    const std::string& dir() const;
    // True once 2 × readerThreads reads timed out: every later brick() throws StoreError (a
    // single timeout fails only that brick; docs/FORMAT.md, "Watchdog").
    bool failed() const;

private:
    BrickStore();
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace svr
