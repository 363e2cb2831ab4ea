// Where the renderer gets bricks from: the dataset's shape, per-brick summaries for the cut and
// empty-space skipping, and decoded bricks. The Berkeley DB store (store/brick_store.h)
// implements it; tests implement it over bricks built in memory.
#pragma once

#include <atomic>
#include <cstdint>

#include "octree/brick.h"
#include "octree/level_geometry.h"
#include "volume/volume_info.h"

namespace svr {

class BrickProvider {
public:
    virtual ~BrickProvider() = default;

    // Names this provider for the lifetime of the process: renderers key what they keep of a
    // dataset by it (an address can be reused by the next dataset opened).
    std::uint64_t datasetId() const { return mDatasetId; }

    virtual const VolumeInfo& volume() const = 0;
    virtual const LevelGeometry& geometry() const = 0;

    // Summary of one brick; a key outside the geometry gives a NodeInfo without kNodeExists.
    // Cheap (an index lookup), never reads a payload. Thread-safe.
    virtual NodeInfo node(const BrickKey& key) const = 0;

    // The decoded brick. Thread-safe; may block on I/O and decoding. Throws on corruption.
    virtual BrickPtr brick(const BrickKey& key) = 0;

private:
    static std::uint64_t nextDatasetId() {
        static std::atomic<std::uint64_t> next{1};
        return next.fetch_add(1, std::memory_order_relaxed);
    }
    std::uint64_t mDatasetId = nextDatasetId();
};

} // namespace svr
