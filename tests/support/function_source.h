// Test fixture: a VolumeSource whose voxels come from a function of (x, y, z), so a test knows
// every value the builder saw.
#pragma once

#include <functional>

#include "volume/volume_source.h"

namespace svr::test {

class FunctionSource : public VolumeSource {
public:
    using Function = std::function<std::uint16_t(std::int64_t, std::int64_t, std::int64_t)>;
    FunctionSource(VolumeInfo info, Function f) : mInfo(std::move(info)), mF(std::move(f)) {}
    const VolumeInfo& info() const override { return mInfo; }
    void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) override {
        for (std::int64_t z = z0; z < z0 + count; ++z)
            for (std::int64_t y = 0; y < mInfo.dims[1]; ++y)
                for (std::int64_t x = 0; x < mInfo.dims[0]; ++x) *out++ = mF(x, y, z);
    }
    void rewind() override {}
    std::uint64_t sourceBytes() const override {
        return std::uint64_t(mInfo.voxelCount()) * std::uint64_t(bytesPerVoxel(mInfo.sourceType));
    }

private:
    VolumeInfo mInfo;
    Function mF;
};

inline VolumeInfo smallInfo(std::int64_t w, std::int64_t h, std::int64_t d, VolumeKind kind = VolumeKind::Scalar) {
    VolumeInfo info;
    info.dims = {w, h, d};
    info.kind = kind;
    info.storedBits = 8;
    info.sourceType = VoxelType::UInt8;
    return info;
}

} // namespace svr::test
