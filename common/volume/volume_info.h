// What a volume is: its grid, its voxels' type on disk, whether it holds scalars or labels, and
// how its stored values map back to real units. Every reader produces one; the database keeps it.
//
// Stored values. Inside svr every voxel is a uint16 "stored value" (8-bit data uses 0..255):
//   uint8  -> v            int8  -> v + 128        (storedBits 8)
//   uint16 -> v            int16 -> v + 32768      (storedBits 16)
//   32- and 64-bit integers -> v - min when max - min <= 65535 (exact), else as floats
//   float32, float64 -> round((v - min) / (max - min) * 65535)  (storedBits 16)
// (min/max from a pre-pass over the file), and `mapping` turns a stored value back into real
// units: real = slope * stored + intercept (the file's rescale slope/intercept folded in).
// Labels of any integer type (or integral floats) are stored as their value, 0..65535.
//
// Coordinates: x is fastest in memory, then y, then z; voxel (i,j,k) has its centre at
// ((i+0.5)*sx, (j+0.5)*sy, (k+0.5)*sz) in millimetres in the volume's own frame, so the volume
// spans [0, dims*spacing]. Orientation in the scanner frame (space directions) is kept for
// display but rendering happens in this frame.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace svr {

// The voxel types a file may hold (the database keeps the source's type for display).
enum class VoxelType { UInt8, Int8, UInt16, Int16, UInt32, Int32, UInt64, Int64, Float32, Float64 };
enum class ByteOrder { Little, Big };
enum class VolumeKind { Scalar, Label };

const char* toString(VoxelType type);
const char* toString(ByteOrder order);
const char* toString(VolumeKind kind);
int bytesPerVoxel(VoxelType type);
// Parses "uint8", "int16", ... (also "u8", "short", "float", "double"); throws svr::Error
// otherwise.
VoxelType parseVoxelType(const std::string& text);
VolumeKind parseVolumeKind(const std::string& text);

struct ValueMapping {
    double slope = 1.0;
    double intercept = 0.0;
    std::string unit; // "HU", "" when unknown
    double toReal(double stored) const { return slope * stored + intercept; }
    double toStored(double real) const { return (real - intercept) / slope; }
};

// A range of real values; lo >= hi: unknown.
struct ValueWindow {
    double lo = 0.0, hi = 0.0;
    bool known() const { return hi > lo; }
};

struct LabelInfo {
    std::uint16_t value = 0;
    std::string name;
    std::array<std::uint8_t, 4> rgba{{255, 255, 255, 255}};
};

// The colour of a label whose file gives none: golden-angle hues, so neighbouring values differ
// (readers give it to named labels without a colour table; the renderer to unlisted values).
std::array<std::uint8_t, 4> labelPaletteColor(std::uint32_t value);

// The most voxels along one axis svr reads (validate below). Header parsers refuse larger sizes
// as they read them, so products of sizes never overflow before validate runs.
constexpr std::int64_t kMaxVolumeSide = 65536;

struct VolumeInfo {
    std::array<std::int64_t, 3> dims{{0, 0, 0}};
    std::array<double, 3> spacing{{1.0, 1.0, 1.0}};          // mm per voxel along x, y, z
    std::array<double, 3> origin{{0.0, 0.0, 0.0}};           // scanner-frame position of voxel 0
    std::array<std::array<double, 3>, 3> directions{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    VoxelType sourceType = VoxelType::UInt8; // type in the file
    ByteOrder sourceOrder = ByteOrder::Little;
    VolumeKind kind = VolumeKind::Scalar;
    int storedBits = 8; // 8 or 16
    ValueMapping mapping;
    std::vector<LabelInfo> labels; // label volumes: names and colours when known
    std::string name;              // a short name for listings ("Cranium")
    // Scalar data: the foreground's display window in real units (value_window.h), derived from
    // the dataset's histogram when it is opened (not stored); unknown for a bare source.
    ValueWindow window;

    std::int64_t voxelCount() const { return dims[0] * dims[1] * dims[2]; }
    std::int64_t sliceVoxels() const { return dims[0] * dims[1]; }
    std::uint32_t maxStored() const { return storedBits == 8 ? 255u : 65535u; }
};

// Checks dims and spacing are sane (each dim in [1, kMaxVolumeSide], total below 2^40 voxels, spacing
// finite and positive); throws svr::Error naming `what` otherwise.
void validate(const VolumeInfo& info, const std::string& what);

} // namespace svr
