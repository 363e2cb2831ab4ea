#include "volume/volume_info.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include "core/error.h"

namespace svr {

std::array<std::uint8_t, 4> labelPaletteColor(std::uint32_t value) {
    const double h = std::fmod(double(value) * 0.618033988749895, 1.0) * 6.0;
    const double f = h - std::floor(h);
    const double v = 0.9, s = 0.7;
    const double p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = v, g = p, b = q;
    switch (int(h)) {
    case 0: r = v, g = t, b = p; break;
    case 1: r = q, g = v, b = p; break;
    case 2: r = p, g = v, b = t; break;
    case 3: r = p, g = q, b = v; break;
    case 4: r = t, g = p, b = v; break;
    default: break;
    }
    auto byte = [](double c) { return std::uint8_t(std::lround(c * 255.0)); };
    return {{byte(r), byte(g), byte(b), 255}};
}


const char* toString(VoxelType type) {
    switch (type) {
    case VoxelType::UInt8: return "uint8";
    case VoxelType::Int8: return "int8";
    case VoxelType::UInt16: return "uint16";
    case VoxelType::Int16: return "int16";
    case VoxelType::UInt32: return "uint32";
    case VoxelType::Int32: return "int32";
    case VoxelType::UInt64: return "uint64";
    case VoxelType::Int64: return "int64";
    case VoxelType::Float32: return "float32";
    case VoxelType::Float64: return "float64";
    }
    return "?";
}

const char* toString(ByteOrder order) { return order == ByteOrder::Little ? "little" : "big"; }

const char* toString(VolumeKind kind) { return kind == VolumeKind::Scalar ? "scalar" : "label"; }

int bytesPerVoxel(VoxelType type) {
    switch (type) {
    case VoxelType::UInt8:
    case VoxelType::Int8: return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16: return 2;
    case VoxelType::UInt32:
    case VoxelType::Int32:
    case VoxelType::Float32: return 4;
    case VoxelType::UInt64:
    case VoxelType::Int64:
    case VoxelType::Float64: return 8;
    }
    return 0;
}

VoxelType parseVoxelType(const std::string& text) {
    std::string t = text;
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return char(std::tolower(c)); });
    if (t == "uint8" || t == "u8" || t == "uchar" || t == "unsigned char" || t == "uint8_t") return VoxelType::UInt8;
    if (t == "int8" || t == "i8" || t == "char" || t == "signed char" || t == "int8_t") return VoxelType::Int8;
    if (t == "uint16" || t == "u16" || t == "ushort" || t == "unsigned short" || t == "uint16_t") return VoxelType::UInt16;
    if (t == "int16" || t == "i16" || t == "short" || t == "signed short" || t == "int16_t") return VoxelType::Int16;
    if (t == "uint32" || t == "u32" || t == "uint" || t == "unsigned int" || t == "uint32_t") return VoxelType::UInt32;
    if (t == "int32" || t == "i32" || t == "int" || t == "signed int" || t == "int32_t") return VoxelType::Int32;
    if (t == "uint64" || t == "u64" || t == "ulonglong" || t == "unsigned long long" || t == "uint64_t") return VoxelType::UInt64;
    if (t == "int64" || t == "i64" || t == "longlong" || t == "long long" || t == "int64_t") return VoxelType::Int64;
    if (t == "float32" || t == "f32" || t == "float") return VoxelType::Float32;
    if (t == "float64" || t == "f64" || t == "double") return VoxelType::Float64;
    throw Error("unknown voxel type '" + text +
                "' (use uint8, int8, uint16, int16, uint32, int32, uint64, int64, float32 or float64)");
}

VolumeKind parseVolumeKind(const std::string& text) {
    if (text == "scalar") return VolumeKind::Scalar;
    if (text == "label" || text == "labels") return VolumeKind::Label;
    throw Error("unknown volume kind '" + text + "' (use scalar or label)");
}

void validate(const VolumeInfo& info, const std::string& what) {
    for (int a = 0; a < 3; ++a) {
        if (info.dims[a] < 1 || info.dims[a] > kMaxVolumeSide)
            throw fileError(what, "dimension " + std::to_string(a) + " is " +
                                      std::to_string(info.dims[a]) + " (must be 1.." +
                                      std::to_string(kMaxVolumeSide) + ")");
        if (!std::isfinite(info.spacing[a]) || info.spacing[a] <= 0)
            throw fileError(what, "spacing along axis " + std::to_string(a) +
                                      " must be a positive finite number");
    }
    if (info.voxelCount() > (std::int64_t(1) << 40))
        throw fileError(what, "volume of " + std::to_string(info.voxelCount()) +
                                  " voxels is larger than svr supports (2^40)");
    if (info.storedBits != 8 && info.storedBits != 16)
        throw fileError(what, "stored bits must be 8 or 16");
    if (!std::isfinite(info.mapping.slope) || info.mapping.slope == 0 ||
        !std::isfinite(info.mapping.intercept))
        throw fileError(what, "value mapping (rescale slope/intercept) must be finite, slope non-zero");
}

} // namespace svr
