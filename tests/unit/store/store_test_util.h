// Helpers for the store tests: scratch folders, random bricks of every method, and a small
// dataset written through DatasetWriter with its original bricks kept for comparison.
#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "octree/brick.h"
#include "store/brick_store.h"
#include "store/dataset_metadata.h"

namespace svr::test {

// A fresh folder under the system temp dir, removed with everything in it at destruction.
class ScratchDir {
public:
    ScratchDir();
    ~ScratchDir();
    const std::filesystem::path& path() const { return mPath; }
    std::string operator/(const std::string& name) const { return (mPath / name).string(); }

private:
    std::filesystem::path mPath;
};

enum class BrickStyle { Random, Smooth, Uniform, UniformUnflagged, Narrow };

// A brick of `key`'s method (apron 1 for linear) with values below 2^bits.
Brick makeBrick(const BrickKey& key, int edge, int bits, BrickStyle style, std::mt19937& rng);

// Every voxel, uniform bricks expanded, as 8-byte split voxels or as values.
std::vector<SplitVoxel> expandSplit(const Brick& b);
std::vector<std::uint16_t> expandValues(const Brick& b);
// Same key, edge, apron, min/max and voxels (uniform or not).
bool sameBrick(const Brick& a, const Brick& b);

// The NodeInfo the store must report, computed here independently of the store's code.
NodeInfo expectedNode(const Brick& b);

struct TestDataset {
    std::string dir;
    DatasetMetadata metadata;             // as given to commit
    std::map<std::uint64_t, Brick> bricks; // every brick written, by packed key
    std::map<std::uint64_t, NodeInfo> linearLevelZero; // the nodes put for linear level 0
};

// Level-0 voxel (x, y, z), inside the volume, as the nearest bricks written hold it.
std::uint16_t sourceVoxel(const TestDataset& t, std::int64_t x, std::int64_t y, std::int64_t z);
// The same for nearest's level `level`.
std::uint16_t levelVoxel(const TestDataset& t, int level, std::int64_t x, std::int64_t y,
                         std::int64_t z);

// A split brick as the store serves it: every uniform voxel's plane word the octahedral normal
// of the central differences of nearest's values on its level (store/uniform_normals.h),
// computed here voxel by voxel from the written bricks, 0 where they vanish.
Brick withUniformNormals(const TestDataset& t, const Brick& split);
// A nearest brick as the store serves it: its voxels and a one-voxel apron of its level's
// voxels around it (clamped to the volume), computed here from the written bricks.
Brick withNearestApron(const TestDataset& t, const Brick& nearest);
// A written brick as the store serves it (withUniformNormals for split, withNearestApron for
// nearest, else itself).
Brick served(const TestDataset& t, const Brick& written);

// Opens a dataset serving its bricks exactly as stored (StoreOptions::shadingNormals and
// nearestApron off), for
// tests of the storage layer alone.
std::shared_ptr<BrickStore> openAsStored(const std::string& dir);

VolumeInfo makeVolume(std::array<std::int64_t, 3> dims, int bits);
DatasetMetadata makeMetadata(const VolumeInfo& volume, int edge);

// Writes every stored brick (store::storedLevel) of every method and level with a mix of styles,
// and the exact nodes of linear level 0 (computed here from those bricks, apron included).
TestDataset writeDataset(const std::string& dir, std::array<std::int64_t, 3> dims, int edge,
                         int bits, unsigned seed, bool overwrite = false);

} // namespace svr::test
