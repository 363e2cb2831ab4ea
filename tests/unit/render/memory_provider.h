// Test fixture: a BrickProvider over bricks built in memory from a function of the voxel
// index, with the simple baseline rules for every level (split: uniform mean of the 8
// children unless a test supplies its own split voxels; nearest: median; linear: mean, with a
// one-voxel apron). Not a product part: the real store is common/store.
#pragma once

#include <atomic>
#include <functional>
#include <map>
#include <mutex>
#include <vector>

#include "octree/brick_provider.h"

namespace svr::test {

struct MemoryVolume {
    VolumeInfo info;
    std::function<std::uint16_t(int, int, int)> value;  // level-0 stored value at (i, j, k)
    // Optional: split voxels of a level (replacing the baseline); level 0 included.
    std::function<bool(int level, int i, int j, int k, SplitVoxel& out)> splitOverride;
    int brickEdge = 8;
};

class MemoryProvider : public BrickProvider {
public:
    explicit MemoryProvider(const MemoryVolume& volume);

    const VolumeInfo& volume() const override { return mInfo; }
    const LevelGeometry& geometry() const override { return mGeometry; }
    NodeInfo node(const BrickKey& key) const override;
    BrickKey keyOf(Method m, int level, std::int64_t index) const; // brick order, x fastest
    BrickPtr brick(const BrickKey& key) override;

    std::int64_t brickCalls() const { return mBrickCalls; }
    std::int64_t nodeCalls() const { return mNodeCalls; }

private:
    struct Level {
        std::array<std::int64_t, 3> dims;
        std::vector<std::uint16_t> nearest, linear;
        std::vector<SplitVoxel> split;
    };
    std::size_t index(const Level& l, std::int64_t i, std::int64_t j, std::int64_t k) const;
    Brick makeBrick(const BrickKey& key) const;

    VolumeInfo mInfo;
    LevelGeometry mGeometry;
    std::vector<Level> mLevels;
    std::map<std::uint64_t, BrickPtr> mBricks;
    std::map<std::uint64_t, NodeInfo> mNodes;
    mutable std::atomic<std::int64_t> mNodeCalls{0};
    std::atomic<std::int64_t> mBrickCalls{0};
    std::mutex mMutex;
};

} // namespace svr::test
