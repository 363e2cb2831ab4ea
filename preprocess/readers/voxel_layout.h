// What every header parser produces: where a volume's voxels are and how they are encoded. One
// VolumeSource (readers/layout_source.h) streams any layout, so raw, NRRD and NIfTI share a
// single data path.
//
//   file  [ ... dataOffset bytes ... | voxel stream .................................. ]
//                                    raw: the voxels start here
//                                    gzip: a gzip stream starts here; its decompressed bytes
//                                    hold `streamSkip` bytes to ignore, then the voxels
#pragma once

#include <cstdint>
#include <string>

#include "volume/volume_info.h"

namespace svr {

enum class Encoding { Raw, Gzip };

const char* toString(Encoding encoding);

struct VoxelLayout {
    std::string path;     // the file the user named (errors name it)
    std::string format;   // "raw", "nrrd", "nifti-1"
    std::string dataPath; // the file holding the voxels (== path unless detached)
    std::uint64_t dataOffset = 0;
    std::uint64_t streamSkip = 0; // gzip only: decompressed bytes before the voxels
    Encoding encoding = Encoding::Raw;
    VoxelType type = VoxelType::UInt8;
    ByteOrder order = ByteOrder::Little;
    // real = fileSlope * fileValue + fileIntercept (NRRD svr_rescale_*, NIfTI scl_slope/inter).
    // An NRRD written by svr holds stored values, so its slope/intercept are already folded.
    double fileSlope = 1.0;
    double fileIntercept = 0.0;
    // 3-D volumes the file holds one after another (a 4-D series: NIfTI dim[4..7], an NRRD's
    // last axis), and the one the layout addresses (probeVolume's OpenOptions::frame).
    std::int64_t frames = 1;
    std::int64_t frame = 0;
    // dims, spacing, origin, directions, kind, labels, name and unit; the source fills in
    // sourceType, sourceOrder, storedBits and the folded mapping.
    VolumeInfo info;

    std::uint64_t dataBytes() const {
        return std::uint64_t(info.voxelCount()) * std::uint64_t(bytesPerVoxel(type));
    }
};

// The fields every parsed header (NRRD, NIfTI) gives a layout the same way.
template <typename Header>
VoxelLayout layoutFromHeader(const Header& h, const std::string& path, const char* format) {
    VoxelLayout layout;
    layout.path = path;
    layout.format = format;
    layout.type = h.type;
    layout.order = h.order;
    layout.fileSlope = h.slope;
    layout.fileIntercept = h.intercept;
    layout.frames = h.frames;
    layout.info.dims = h.dims;
    layout.info.spacing = h.spacing;
    layout.info.directions = h.directions;
    layout.info.origin = h.origin;
    return layout;
}

} // namespace svr
