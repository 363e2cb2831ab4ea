// The metadata record of a dataset: what the volume is, how the octree was built, and summary
// statistics. Stored as JSON (docs/FORMAT.md); round-trips exactly through toJson/fromJson.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "octree/brick_key.h"
#include "octree/level_geometry.h"
#include "volume/volume_info.h"

namespace svr {

constexpr int kFormatVersion = 2; // 2: linear level 0 is derived, not stored

struct LevelSummary {
    std::int64_t bricks = 0;        // bricks of this level (per method)
    std::int64_t uniformBricks = 0; // of the split method
    double splitFraction = 0.0;     // split voxels / voxels at this level (split method)
    std::array<std::uint64_t, kMethodCount> storedBytes{}; // compressed payload bytes per method
};

struct DatasetMetadata {
    int formatVersion = kFormatVersion;
    VolumeInfo volume;
    LevelGeometry geometry;
    std::vector<std::uint64_t> histogram; // 256 bins over [minStored, maxStored]
    std::uint32_t minStored = 0, maxStored = 0;
    std::vector<LevelSummary> levels;     // one per level
    nlohmann::json build;                 // build parameters and timings (threshold, threads, ...)

    nlohmann::json toJson() const;
    static DatasetMetadata fromJson(const nlohmann::json& j); // throws svr::Error when malformed
};

} // namespace svr
