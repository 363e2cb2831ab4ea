// Accuracy in data space: how well each method's coarse levels reproduce the original voxels,
// evaluated at every level-0 voxel centre (or every `stride`-th along each axis).
// Scalars: RMSE in real units. Labels: the fraction of level-0 voxels given the wrong label.
#pragma once

#include <cstdint>
#include <vector>

#include "octree/brick_provider.h"
#include "volume/volume_source.h"

namespace svr {

struct LevelAccuracy {
    int level = 0;
    Method method = Method::Split;
    std::int64_t samples = 0;
    double rmse = 0.0;             // real units (scalar volumes)
    double misclassified = 0.0;    // fraction of samples (label volumes; also reported for scalars: value differs)
    // Where the object's outline goes (value 0 is background, label 0 or air): of the samples
    // whose true value is not 0, the fraction given 0 (lost), and the samples given a non-zero
    // value where the truth is 0 (gained), as a fraction of the same true non-zero count.
    // Lost > gained: the method shrinks the object; gained > lost: it grows it.
    double foregroundLost = 0.0;
    double foregroundGained = 0.0;
};

// The value each method reconstructs at a level-0 voxel centre from level `level`:
// split -> the side of the plane the centre lies on; nearest -> the voxel's value;
// linear -> trilinear interpolation (rounded to a stored value).
std::uint16_t reconstructAt(BrickProvider& store, Method method, int level, std::int64_t x,
                            std::int64_t y, std::int64_t z);

// Streams `original` once; every level >= 1 of every method. `stride` >= 1 subsamples.
std::vector<LevelAccuracy> measureAccuracy(BrickProvider& store, VolumeSource& original, int stride,
                                           unsigned threads, bool showProgress);

} // namespace svr
