// Where the renderer gets bricks from: the dataset's shape, per-brick summaries for the cut and
// empty-space skipping, and decoded bricks. The Berkeley DB store (store/brick_store.h)
// implements it; tests implement it over bricks built in memory.
#pragma once

#include "octree/brick.h"
#include "octree/level_geometry.h"
#include "volume/volume_info.h"

namespace svr {

class BrickProvider {
public:
    virtual ~BrickProvider() = default;

    virtual const VolumeInfo& volume() const = 0;
    virtual const LevelGeometry& geometry() const = 0;

    // Summary of one brick; a key outside the geometry gives a NodeInfo without kNodeExists.
    // Cheap (an index lookup), never reads a payload. Thread-safe.
    virtual NodeInfo node(const BrickKey& key) const = 0;

    // The decoded brick. Thread-safe; may block on I/O and decoding. Throws on corruption.
    virtual BrickPtr brick(const BrickKey& key) = 0;
};

} // namespace svr
