// Builds a split-voxel octree dataset (all three methods' pyramids) from a volume streamed slab
// by slab: every level is a stage that receives its slices in z order, cuts finished brick rows
// into bricks, and produces the next level's slices as soon as their input window is complete.
// Memory is a few dozen slices per level, never the volume.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include "store/dataset_metadata.h"
#include "volume/volume_source.h"

namespace svr {

struct BuildOptions {
    std::optional<VolumeKind> kind;  // override the source's kind
    std::optional<float> threshold;  // split separation threshold in stored units
    int brickEdge = 32;
    std::int64_t memoryLimitMB = 0;  // 0: no limit
    unsigned threads = 0;            // 0: one per core
    bool overwrite = false;
    bool showProgress = true;
    std::string sourceName;          // recorded in the metadata
    std::optional<std::int64_t> frame; // the volume of a series it was (recorded too)
};

// Where a build's time went (svr-preprocess build --timings), seconds of wall time per thread.
// The pipeline thread streams slices through the levels; the row writer thread has each brick
// row cut, encoded and stored on the pool (beside the fit), and the pipeline runs a row job
// itself when two are already waiting.
struct BuildTimings {
    double readerBusy = 0.0;    // the reader thread: reading slabs and counting the histogram
    double readerWait = 0.0;    // the pipeline waiting for the next slab
    double childSlices = 0.0;   // the pipeline making the next levels' slices (the fit), pool included
    double rowsOnPipeline = 0.0; // the pipeline running row jobs (the queue was full)
    double rowsOnWriter = 0.0;  // the row writer thread running row jobs
    double stores = 0.0;        // puts storing records in Berkeley DB, which they do one at a time
    double finish = 0.0;        // the pipeline waiting for the last rows after the last slice
};

struct BuildReport {
    double seconds = 0.0;
    double commitSeconds = 0.0;        // verify + fsync + rename, included in seconds
    std::uint64_t sourceBytes = 0;
    std::uint64_t databaseBytes = 0;   // compressed payload bytes
    std::uint64_t directoryBytes = 0;  // the dataset directory on disk
    std::uint64_t estimatedMemoryBytes = 0;
    std::uint64_t peakMemoryBytes = 0; // peak resident set of the process
    double splitPercent = 0.0;         // split voxels over all voxels of levels >= 1
    BuildTimings timings;
    DatasetMetadata metadata;
};

// Bytes the pipeline's slice buffers need for a volume of these dims (the dominant term of the
// builder's memory; compared against --memory-limit before anything is written).
std::uint64_t estimateBuildMemory(const std::array<std::int64_t, 3>& dims, int brickEdge);

// Default split threshold: 10 for 8-bit data (the source's value), and for 16-bit data the same
// fraction (10/255) of the stored value range actually used.
float defaultThreshold(const VolumeInfo& info, std::uint32_t minStored, std::uint32_t maxStored);

// Builds the dataset into `outputDir` atomically (store/brick_store.h). Throws svr::Error.
BuildReport buildDataset(VolumeSource& source, const std::string& outputDir, const BuildOptions& options);

} // namespace svr
