// A volume read as a stream of z-slices, so volumes far larger than memory can be processed.
// Readers (raw, NRRD, NIfTI) and the phantom generator implement it; the octree builder, the
// statistics pass and the NRRD writer consume it.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include "core/error.h"
#include "volume/volume_info.h"

namespace svr {

class VolumeSource {
public:
    virtual ~VolumeSource() = default;

    virtual const VolumeInfo& info() const = 0;

    // Fills `out` with stored values (see volume_info.h) of slices [z0, z0 + count), x fastest.
    // Calls must come in increasing, non-overlapping z order (a gzip stream cannot seek back);
    // rewind() starts again at z = 0. Throws svr::Error on a read failure (truncated file ...).
    virtual void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) = 0;

    virtual void rewind() = 0;

    // True for a source that makes its slices rather than reading them (a phantom): then
    // sliceAt() gives any slice of the volume, from any number of threads at once, and a
    // consumer may make a slab's slices in parallel instead of calling readSlices.
    virtual bool slicesAtAnyTime() const { return false; }
    // Stored values of slice z, as readSlices gives them; only where slicesAtAnyTime().
    virtual void sliceAt(std::int64_t, std::uint16_t*) const {
        throw Error("this volume source reads its slices in order only (readSlices)");
    }

    // Bytes the source occupies in its original form (for MB/s and ratios).
    virtual std::uint64_t sourceBytes() const = 0;

    // The smallest and largest stored value, when the source knows them without a pass over
    // its voxels (a type it maps over its range after a pre-pass of its own); empty otherwise.
    struct StoredRange {
        std::uint32_t lo = 0, hi = 0;
    };
    virtual std::optional<StoredRange> storedRange() const { return std::nullopt; }
};

using VolumeSourcePtr = std::unique_ptr<VolumeSource>;

} // namespace svr
