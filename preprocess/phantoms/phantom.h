// Generated test volumes (SPEC §3): a CT-like head, a label scene of solids (the source's
// "statues"), one-voxel sheets and tubes, nested shells. Each is a VolumeSource that computes
// slices on demand (memory O(slice), any size, deterministic for a seed) and knows its analytic
// ground truth, so tests and the evaluation can compare against the continuous scene.
//
// Spec strings name a phantom where a file path is expected (the builder accepts them, so a
// machine can make its data without carrying files):  phantom:NAME:WxHxD[:SEED]
//   phantom:ct:512x512x400      phantom:labels:1911x1908x1813:7
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/vec.h"
#include "volume/volume_source.h"

namespace svr {

class Phantom : public VolumeSource {
public:
    const VolumeInfo& info() const override { return mInfo; }

    // Slices in increasing, non-overlapping z order, as for any source (so code tested on
    // phantoms also works on gzip files); out-of-range or backwards reads are svr::Error.
    void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) override;
    void rewind() override { mNextZ = 0; }
    std::uint64_t sourceBytes() const override;
    bool slicesAtAnyTime() const override { return true; }
    void sliceAt(std::int64_t z, std::uint16_t* out) const override;

    // Stored values of slice z (dims[0] * dims[1] of them, x fastest). Random access and
    // thread-safe (no state is touched), so a caller may render slices in parallel.
    virtual void renderSlice(std::int64_t z, std::uint16_t* out) const = 0;

    // Ground truth at a point in voxel units (voxel (i,j,k) spans [i,i+1)x[j,j+1)x[k,k+1)):
    // the noise-free stored value of the continuous scene, or the label there.
    virtual bool hasTruth() const { return true; }
    virtual float truthAt(Vec3 pVoxelUnits) const = 0;

    // Largest |voxel - truth at its centre| away from boundaries, in stored units (noise).
    virtual float noiseAmplitude() const { return 0.f; }

    const std::string& kindName() const { return mKindName; }
    std::uint64_t seed() const { return mSeed; }

protected:
    Phantom(std::string kindName, VolumeInfo info, std::uint64_t seed);

    VolumeInfo mInfo;

private:
    std::string mKindName;
    std::uint64_t mSeed;
    std::int64_t mNextZ = 0;
};

using PhantomPtr = std::unique_ptr<Phantom>;

// The phantom names: "ct", "labels" (alias "statues"), "sheets", "shells".
const std::vector<std::string>& phantomNames();

// Throws svr::Error listing the valid names for an unknown `name`, and for dims that
// validate() rejects. Construction is instant at any size: nothing is generated until read.
PhantomPtr createPhantom(const std::string& name, std::array<std::int64_t, 3> dims,
                         std::uint64_t seed = 1);
VolumeSourcePtr makePhantom(const std::string& name, std::array<std::int64_t, 3> dims,
                            std::uint64_t seed = 1);

// "phantom:NAME:WxHxD[:SEED]" (see above). isPhantomSpec only looks at the prefix, so a
// malformed spec still goes to makePhantomFromSpec and gets a clear error.
bool isPhantomSpec(const std::string& text);
PhantomPtr createPhantomFromSpec(const std::string& spec);
VolumeSourcePtr makePhantomFromSpec(const std::string& spec);

} // namespace svr
