// NIfTI-1 volumes: .nii and .nii.gz (gzip found by its magic), both byte orders, and .hdr/.img
// pairs (magic ni1). Label atlases pick up MRIcron sibling files X.nii.txt (names) and X.nii.lut
// (colours). Parsers take bytes so they can be fuzzed.
//
// The 348-byte header, fields svr reads (offsets in bytes):
//   0 sizeof_hdr (348; byte-swapped 348 means big-endian)   40 dim[8] int16
//   70 datatype int16     72 bitpix int16     76 pixdim[8] float    108 vox_offset float
//   112 scl_slope float   116 scl_inter float 123 xyzt_units char
//   252 qform_code int16  254 sform_code int16  256 quatern_b,c,d, qoffset_x,y,z float
//   280 srow_x[4], srow_y[4], srow_z[4] float   344 magic "n+1\0" (single file) or "ni1\0" (pair)
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "readers/voxel_layout.h"

namespace svr {

struct NiftiHeader {
    ByteOrder order = ByteOrder::Little;
    bool pair = false; // ni1: voxels in the sibling .img file
    VoxelType type = VoxelType::UInt8;
    std::array<std::int64_t, 3> dims{{0, 0, 0}};
    std::int64_t frames = 1; // 3-D volumes in the file (a 4-D series)
    std::array<double, 3> spacing{{1.0, 1.0, 1.0}}; // mm
    // Left-posterior-superior, as NRRD and DICOM (NIfTI's RAS is converted).
    std::array<std::array<double, 3>, 3> directions{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    std::array<double, 3> origin{{0.0, 0.0, 0.0}};
    std::uint64_t voxOffset = 352;
    double slope = 1.0;
    double intercept = 0.0;
    int intentCode = 0;   // NIFTI_INTENT_LABEL (1002): the voxels are labels
    std::string description;
};

constexpr int kNiftiIntentLabel = 1002;

constexpr std::size_t kNiftiHeaderBytes = 348;

// Parses the first 348 (or more) bytes of a NIfTI-1 file. Throws svr::Error "PATH: problem".
NiftiHeader parseNiftiHeader(std::string_view bytes, const std::string& path);

// True when `bytes` start like a NIfTI-1 header (either byte order, n+1 or ni1 magic).
bool looksLikeNifti(std::string_view bytes);

// MRIcron label names: lines "index name [more]"; blank lines and '#' comments are skipped.
std::vector<LabelInfo> parseLabelNames(std::string_view text, const std::string& path);

// MRIcron colour table: exactly 768 bytes, 256 reds, then 256 greens, then 256 blues.
std::array<std::array<std::uint8_t, 3>, 256> parseMricronLut(std::string_view bytes,
                                                             const std::string& path);

// Reads the header of the NIfTI file at `path` (and its label siblings unless `noLabels`) and
// says where its voxels are.
VoxelLayout niftiLayout(const std::string& path, bool noLabels = false);

} // namespace svr
