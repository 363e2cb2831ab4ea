// Opening any supported volume file: picks the reader from the extension and the magic bytes
// (.nrrd, .nhdr, .nii, .nii.gz, .hdr; anything else is raw and needs explicit options) and
// returns the one streaming VolumeSource. Also the shared --raw-* / --kind command-line options.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>

#include "readers/voxel_layout.h"
#include "volume/volume_source.h"

namespace svr {

class Args;

struct OpenOptions {
    std::optional<VolumeKind> kind; // overrides what the file says (and NIfTI label siblings)
    std::string unit;               // overrides the unit ("HU"); empty keeps the file's
    // Raw input: set rawDims (all > 0) to read the file as headerless voxels. Also forces raw
    // reading of a file that has a header (use rawOffset to skip it).
    std::array<std::int64_t, 3> rawDims{{0, 0, 0}};
    VoxelType rawType = VoxelType::UInt8;
    ByteOrder rawOrder = ByteOrder::Little;
    std::array<double, 3> rawSpacing{{1.0, 1.0, 1.0}};
    std::uint64_t rawOffset = 0;
    // Which 3-D volume of a 4-D series to read, from 0; a series needs it, a single volume
    // takes none (or 0).
    std::optional<std::int64_t> frame;

    bool isRaw() const { return rawDims[0] > 0 || rawDims[1] > 0 || rawDims[2] > 0; }
};

// Where the voxels of `path` are and how they are encoded, from its header (or the raw options).
// Reads only headers. Throws svr::Error "PATH: problem".
VoxelLayout probeVolume(const std::string& path, const OpenOptions& options = {});

// probeVolume + openLayout: a source positioned at z = 0.
VolumeSourcePtr openVolume(const std::string& path, const OpenOptions& options = {});

// The options --raw-dims WxHxD --raw-type T --raw-endian little|big --raw-spacing X,Y,Z
// --raw-offset N --kind scalar|label --unit U --frame N, as every tool that reads volumes
// spells them.
OpenOptions openOptionsFromArgs(const Args& args);
const std::set<std::string>& openOptionNames();
extern const char* const kOpenOptionsHelp;

} // namespace svr
