#include "readers/open_volume.h"

#include <algorithm>
#include <cstdint>

#include "core/args.h"
#include "core/error.h"
#include "readers/file_io.h"
#include "readers/layout_source.h"
#include "readers/nifti_reader.h"
#include "readers/nrrd_reader.h"

namespace svr {
namespace {

std::string stemOf(const std::string& path) {
    auto slash = path.find_last_of('/');
    std::string name = path.substr(slash == std::string::npos ? 0 : slash + 1);
    auto dot = name.find('.');
    return dot == 0 || dot == std::string::npos ? name : name.substr(0, dot);
}

VoxelLayout rawLayout(const std::string& path, const OpenOptions& options) {
    VoxelLayout layout;
    layout.path = path;
    layout.format = "raw";
    layout.dataPath = path;
    layout.type = options.rawType;
    layout.order = options.rawOrder;
    layout.info.dims = options.rawDims;
    layout.info.spacing = options.rawSpacing;
    layout.info.name = stemOf(path);
    regularFileSize(path);
    // A gzip-compressed raw file is read through zlib; the offset then counts decompressed bytes.
    if (hasGzipMagic(path)) {
        layout.encoding = Encoding::Gzip;
        layout.streamSkip = options.rawOffset;
    } else {
        layout.dataOffset = options.rawOffset;
    }
    return layout;
}

enum class Format { Nrrd, Nifti, Unknown };

Format sniff(const std::string& path) {
    const std::string lower = lowerCase(path);
    if (endsWith(lower, ".nrrd") || endsWith(lower, ".nhdr")) return Format::Nrrd;
    if (endsWith(lower, ".nii") || endsWith(lower, ".nii.gz") || endsWith(lower, ".hdr") ||
        endsWith(lower, ".hdr.gz"))
        return Format::Nifti;
    std::string head = readFileBytes(path, 0, kNiftiHeaderBytes);
    if (head.compare(0, 7, "NRRD000") == 0) return Format::Nrrd;
    if (looksLikeNifti(head)) return Format::Nifti;
    if (hasGzipMagic(path) && looksLikeNifti(readGzipPrefix(path, 0, kNiftiHeaderBytes)))
        return Format::Nifti;
    return Format::Unknown;
}

// Points the layout at volume `frame` of a 4-D series (the volumes lie one after another).
void selectFrame(VoxelLayout& layout, std::optional<std::int64_t> frame) {
    const std::int64_t frames = layout.frames;
    if (frames < 1 || std::uint64_t(frames) > UINT64_MAX / std::max<std::uint64_t>(1, layout.dataBytes()))
        throw fileError(layout.path, "the header describes " + std::to_string(frames) +
                                         " volumes, more data than a file can hold");
    if (frames > 1 && !frame)
        throw fileError(layout.path, "holds " + std::to_string(frames) +
                                         " volumes (a 4-D series); pick one with --frame N (0.." +
                                         std::to_string(frames - 1) + ")");
    const std::int64_t f = frame.value_or(0);
    if (f < 0 || f >= frames)
        throw fileError(layout.path,
                        "--frame " + std::to_string(f) + " is out of range: " +
                            (frames == 1 ? std::string("the file holds one volume (frame 0)")
                                         : "the file holds frames 0.." + std::to_string(frames - 1)));
    const std::uint64_t skip = layout.dataBytes() * std::uint64_t(f);
    std::uint64_t& start = layout.encoding == Encoding::Gzip ? layout.streamSkip : layout.dataOffset;
    if (skip > UINT64_MAX - layout.dataBytes() - start)
        throw fileError(layout.path, "--frame " + std::to_string(f) +
                                         " lies beyond the end of any file (" +
                                         std::to_string(layout.dataBytes()) + " bytes a frame)");
    start += skip;
    if (frames > 1) layout.info.name += " [frame " + std::to_string(f) + "]";
    layout.frame = f;
}

} // namespace

VoxelLayout probeVolume(const std::string& path, const OpenOptions& options) {
    regularFileSize(path); // a clear error for a missing file or a directory
    VoxelLayout layout;
    if (options.isRaw()) {
        layout = rawLayout(path, options);
    } else {
        switch (sniff(path)) {
        case Format::Nrrd:
            layout = nrrdLayout(path);
            break;
        case Format::Nifti:
            layout = niftiLayout(path, options.kind == VolumeKind::Scalar);
            break;
        case Format::Unknown:
            throw fileError(
                path, "not a volume svr recognises (no NRRD or NIfTI-1 header); for headerless "
                      "data give --raw-dims WxHxD --raw-type T [--raw-endian --raw-spacing "
                      "--raw-offset]");
        }
    }
    if (options.kind) {
        layout.info.kind = *options.kind;
        if (*options.kind == VolumeKind::Scalar) layout.info.labels.clear();
    }
    if (!options.unit.empty()) layout.info.mapping.unit = options.unit;
    if (layout.info.name.empty()) layout.info.name = stemOf(path);
    selectFrame(layout, options.frame);
    return layout;
}

VolumeSourcePtr openVolume(const std::string& path, const OpenOptions& options) {
    return openLayout(probeVolume(path, options));
}

const char* const kOpenOptionsHelp =
    "  --raw-dims WxHxD       read FILE as headerless voxels of these dimensions\n"
    "  --raw-type T           uint8 | int8 | uint16 | int16 | uint32 | int32 | uint64 | int64 |\n"
    "                         float32 | float64 (default uint8)\n"
    "  --raw-endian E         little | big (default little)\n"
    "  --raw-spacing X,Y,Z    voxel size in mm (default 1,1,1)\n"
    "  --raw-offset N         bytes to skip before the voxels (default 0)\n"
    "  --kind K               scalar | label: override what the file says\n"
    "  --unit U               unit of the real values (HU, ...)\n"
    "  --frame N              the volume to read from a 4-D series (0 first)\n";

const std::set<std::string>& openOptionNames() {
    static const std::set<std::string> names = {
        "raw-dims", "raw-type", "raw-endian", "raw-spacing", "raw-offset", "kind", "unit", "frame"};
    return names;
}

OpenOptions openOptionsFromArgs(const Args& args) {
    OpenOptions o;
    if (auto kind = args.optionalStr("kind")) o.kind = parseVolumeKind(*kind);
    o.unit = args.str("unit", "");
    if (args.has("frame")) o.frame = args.integer("frame", 0);
    const bool anyRaw = args.has("raw-type") || args.has("raw-endian") || args.has("raw-spacing") ||
                        args.has("raw-offset");
    if (!args.has("raw-dims")) {
        if (anyRaw)
            throw Error(
                "--raw-type, --raw-endian, --raw-spacing and --raw-offset need --raw-dims WxHxD");
        return o;
    }
    auto dims = parseIntList(args.required("raw-dims"), 3, "--raw-dims");
    for (int a = 0; a < 3; ++a) {
        if (dims[std::size_t(a)] < 1) throw Error("--raw-dims: dimensions must be positive");
        if (dims[std::size_t(a)] > kMaxVolumeSide)
            throw Error("--raw-dims: " + std::to_string(dims[std::size_t(a)]) +
                        " voxels along an axis; svr reads at most " +
                        std::to_string(kMaxVolumeSide) + " a side");
        o.rawDims[std::size_t(a)] = dims[std::size_t(a)];
    }
    o.rawType = parseVoxelType(args.str("raw-type", "uint8"));
    std::string endian = args.str("raw-endian", "little");
    if (endian == "little")
        o.rawOrder = ByteOrder::Little;
    else if (endian == "big")
        o.rawOrder = ByteOrder::Big;
    else
        throw Error("--raw-endian must be little or big, got '" + endian + "'");
    if (args.has("raw-spacing")) {
        auto sp = parseNumberList(args.required("raw-spacing"), 3, "--raw-spacing");
        for (int a = 0; a < 3; ++a)
            o.rawSpacing[std::size_t(a)] = sp[std::size_t(a)];
    }
    std::int64_t offset = args.integer("raw-offset", 0);
    if (offset < 0) throw Error("--raw-offset must not be negative");
    o.rawOffset = std::uint64_t(offset);
    return o;
}

} // namespace svr
