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
    const std::string& temporaryDir() const; // where the dataset is being built

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

// Bytes the files of a dataset directory occupy (what a user's disk pays for it).
std::uint64_t datasetDiskBytes(const std::string& dir);

struct StoreOptions {
    std::uint64_t cacheBytes = 512ull << 20; // decoded bricks kept (LRU); 0 disables the cache
    int readTimeoutMs = 5000;                // watchdog on one Berkeley DB read
    int readerThreads = 4;                   // threads that perform the Berkeley DB reads
    // Reopens after DB_RUNRECOVERY before the store gives up (each leaks the pages Berkeley DB
    // had cached in the panicked environment; docs/FORMAT.md).
    int maxReopens = 32;
    std::uint64_t dbCacheBytes = 16ull << 20; // Berkeley DB's own page cache (per process)
    // Read the whole file once at open to find all-zero pages, which Berkeley DB's checksums
    // do not cover (docs/FORMAT.md, "Corruption"). Costs one sequential read of bricks.db.
    bool scanPages = true;
    // Fault injection for tests: called on the reader thread before each database read.
    std::function<void(std::uint64_t packedKey)> beforeRead;
};

struct StoreStats {
    std::uint64_t cacheHits = 0, cacheMisses = 0;
    std::uint64_t bytesRead = 0;    // compressed bytes read from the database
    std::uint64_t bytesCached = 0;  // decoded bytes in the cache now
    std::uint64_t reopens = 0;      // environment reopened after DB_RUNRECOVERY
    std::uint64_t joins = 0;        // requests that waited for another thread's read of the key
    std::uint64_t timeouts = 0;     // reads abandoned by the watchdog (the store is then failed)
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
    // True after a read timed out: every later brick() throws StoreError (docs/FORMAT.md).
    bool failed() const;

private:
    BrickStore();
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace svr
