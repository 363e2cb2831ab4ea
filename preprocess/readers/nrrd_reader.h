// NRRD (NRRD0001..0005) headers: attached (.nrrd) and detached (.nhdr + data file), raw and gzip
// encodings, spacing from `spacings` or `space directions`, and the svr_* key/value lines that
// readers/nrrd_writer.h writes. The parser works on bytes so it can be fuzzed.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "readers/voxel_layout.h"

namespace svr {

struct NrrdHeader {
    int version = 0; // the digit of NRRD000x
    VoxelType type = VoxelType::UInt8;
    std::array<std::int64_t, 3> dims{{0, 0, 0}};
    std::int64_t frames = 1; // 3-D volumes in the file (a 4-D series)
    std::array<double, 3> spacing{{1.0, 1.0, 1.0}};
    std::array<std::array<double, 3>, 3> directions{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    std::array<double, 3> origin{{0.0, 0.0, 0.0}};
    bool hasEndian = false;
    ByteOrder order = ByteOrder::Little;
    Encoding encoding = Encoding::Raw;
    std::int64_t byteSkip = 0;   // -1: the data is the last bytes of the file (raw only)
    std::string dataFile;        // empty: attached
    std::size_t headerBytes = 0; // where attached data starts (after the blank line)
    bool endedAtBlankLine = false;
    // svr_* key/values (and the plain NRRD ones we understand)
    bool isLabel = false;
    double slope = 1.0;
    double intercept = 0.0;
    std::string unit;
    std::string name;
    std::vector<LabelInfo> labels;
};

// Parses the header at the start of `text` (which may go on with attached data). `path` only
// names the file in errors. Throws svr::Error "PATH: problem".
NrrdHeader parseNrrdHeader(std::string_view text, const std::string& path);

// Reads the header of the NRRD file at `path` and resolves where its voxels are; detached data
// files are confined to the header's folder.
VoxelLayout nrrdLayout(const std::string& path);

} // namespace svr
