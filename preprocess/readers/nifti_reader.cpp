#include "readers/nifti_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>

#include "core/error.h"
#include "core/patient_frame.h"
#include "readers/file_io.h"

namespace svr {
namespace {

class HeaderBytes {
public:
    HeaderBytes(std::string_view bytes, bool swap) : mBytes(bytes), mSwap(swap) {}

    std::int32_t i32(std::size_t at) const { return std::int32_t(u32(at)); }
    std::int16_t i16(std::size_t at) const {
        std::uint16_t u;
        std::memcpy(&u, mBytes.data() + at, 2);
        if (mSwap) u = __builtin_bswap16(u);
        return std::int16_t(u);
    }
    float f32(std::size_t at) const {
        std::uint32_t u = u32(at);
        float f;
        std::memcpy(&f, &u, 4);
        return f;
    }

private:
    std::uint32_t u32(std::size_t at) const {
        std::uint32_t u;
        std::memcpy(&u, mBytes.data() + at, 4);
        return mSwap ? __builtin_bswap32(u) : u;
    }

    std::string_view mBytes;
    bool mSwap;
};

constexpr bool kHostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;

std::int32_t sizeofHdr(std::string_view bytes, bool swap) {
    return HeaderBytes(bytes, swap).i32(0);
}

VoxelType niftiType(int datatype, const std::string& path) {
    switch (datatype) {
    case 2:
        return VoxelType::UInt8;
    case 256:
        return VoxelType::Int8;
    case 4:
        return VoxelType::Int16;
    case 512:
        return VoxelType::UInt16;
    case 8:
        return VoxelType::Int32;
    case 768:
        return VoxelType::UInt32;
    case 1024:
        return VoxelType::Int64;
    case 1280:
        return VoxelType::UInt64;
    case 16:
        return VoxelType::Float32;
    case 64:
        return VoxelType::Float64;
    default:
        break;
    }
    const char* name = datatype == 32     ? " (complex64)"
                       : datatype == 128  ? " (RGB)"
                       : datatype == 1536 ? " (float128)"
                       : datatype == 1792 ? " (complex128)"
                       : datatype == 2048 ? " (complex256)"
                       : datatype == 2304 ? " (RGBA)"
                                          : "";
    throw fileError(path, "NIfTI datatype " + std::to_string(datatype) + name +
                              " is not supported (one scalar per voxel: 8-, 16-, 32- and 64-bit "
                              "integers, float32, float64)");
}


// Columns of a RAS matrix become unit directions in LPS; false when a column is degenerate.
// A single slice (a 2-D image) may leave its third column zero: it is then the right-handed
// normal of the first two.
bool setDirections(NiftiHeader& h, const double m[3][3]) {
    std::array<std::array<double, 3>, 3> dirs{};
    for (int a = 0; a < 3; ++a) {
        std::array<double, 3> col{{m[0][a], m[1][a], m[2][a]}};
        if (a == 2 && h.dims[2] == 1 && !(length(col) > 0))
            col = cross({{m[0][0], m[1][0], m[2][0]}}, {{m[0][1], m[1][1], m[2][1]}});
        double n = length(col);
        if (!(n > 0) || !std::isfinite(n)) return false;
        dirs[a] = {{0.0 - col[0] / n + 0.0, 0.0 - col[1] / n + 0.0, col[2] / n + 0.0}}; // no -0
    }
    h.directions = dirs;
    return true;
}

void orientation(NiftiHeader& h, const HeaderBytes& b) {
    const int qformCode = b.i16(252), sformCode = b.i16(254);
    if (sformCode > 0) {
        double m[3][3];
        double offset[3];
        for (int r = 0; r < 3; ++r) {
            for (int c = 0; c < 3; ++c)
                m[r][c] = b.f32(280 + std::size_t(r) * 16 + std::size_t(c) * 4);
            offset[r] = b.f32(280 + std::size_t(r) * 16 + 12);
        }
        if (setDirections(h, m) && std::isfinite(offset[0]) && std::isfinite(offset[1]) &&
            std::isfinite(offset[2])) {
            h.origin = {{0.0 - offset[0] + 0.0, 0.0 - offset[1] + 0.0, offset[2] + 0.0}};
            return;
        }
    }
    if (qformCode > 0) {
        // As nifti1_io's quatern_to_mat44: a is derived from b, c, d; qfac flips the third axis.
        double qb = b.f32(256), qc = b.f32(260), qd = b.f32(264);
        double qa = 1.0 - (qb * qb + qc * qc + qd * qd);
        if (qa < 1e-7) {
            double s = 1.0 / std::sqrt(qb * qb + qc * qc + qd * qd);
            qb *= s, qc *= s, qd *= s;
            qa = 0.0;
        } else {
            qa = std::sqrt(qa);
        }
        const double qfac = b.f32(76) < 0 ? -1.0 : 1.0;
        double m[3][3] = {{qa * qa + qb * qb - qc * qc - qd * qd, 2 * (qb * qc - qa * qd),
                           2 * (qb * qd + qa * qc)},
                          {2 * (qb * qc + qa * qd), qa * qa + qc * qc - qb * qb - qd * qd,
                           2 * (qc * qd - qa * qb)},
                          {2 * (qb * qd - qa * qc), 2 * (qc * qd + qa * qb),
                           qa * qa + qd * qd - qc * qc - qb * qb}};
        for (int r = 0; r < 3; ++r)
            m[r][2] *= qfac;
        double ox = b.f32(268), oy = b.f32(272), oz = b.f32(276);
        if (std::isfinite(qa + qb + qc + qd) && setDirections(h, m) && std::isfinite(ox + oy + oz))
            h.origin = {{0.0 - ox + 0.0, 0.0 - oy + 0.0, oz + 0.0}};
    }
}

std::string withoutGz(const std::string& path) {
    return endsWith(lowerCase(path), ".gz") ? path.substr(0, path.size() - 3) : path;
}

} // namespace

bool looksLikeNifti(std::string_view bytes) {
    if (bytes.size() < kNiftiHeaderBytes) return false;
    const bool le = sizeofHdr(bytes, !kHostLittle) == 348,
               be = sizeofHdr(bytes, kHostLittle) == 348;
    std::string_view magic = bytes.substr(344, 4);
    return (le || be) &&
           (magic == std::string_view("n+1\0", 4) || magic == std::string_view("ni1\0", 4));
}

NiftiHeader parseNiftiHeader(std::string_view bytes, const std::string& path) {
    if (bytes.size() < kNiftiHeaderBytes)
        throw fileError(path, "not a NIfTI-1 file (only " + std::to_string(bytes.size()) +
                                  " bytes, a header needs 348)");
    NiftiHeader h;
    bool swap;
    if (sizeofHdr(bytes, !kHostLittle) == 348) {
        h.order = ByteOrder::Little;
        swap = !kHostLittle;
    } else if (sizeofHdr(bytes, kHostLittle) == 348) {
        h.order = ByteOrder::Big;
        swap = kHostLittle;
    } else if (sizeofHdr(bytes, !kHostLittle) == 540 || sizeofHdr(bytes, kHostLittle) == 540) {
        throw fileError(path, "NIfTI-2 files are not supported (convert to NIfTI-1)");
    } else {
        throw fileError(path, "not a NIfTI-1 file (sizeof_hdr is " +
                                  std::to_string(sizeofHdr(bytes, !kHostLittle)) +
                                  ", expected 348)");
    }
    const HeaderBytes b(bytes, swap);
    std::string_view magic = bytes.substr(344, 4);
    if (magic == std::string_view("n+1\0", 4))
        h.pair = false;
    else if (magic == std::string_view("ni1\0", 4))
        h.pair = true;
    else
        throw fileError(path,
                        "not a NIfTI-1 file (no n+1/ni1 magic; Analyze 7.5 is not supported)");

    const int rank = b.i16(40);
    if (rank < 2 || rank > 7)
        throw fileError(path, "NIfTI dim[0] is " + std::to_string(rank) +
                                  " (a volume has 2 to 7 dimensions)");
    for (int a = 0; a < 3; ++a) {
        h.dims[a] = a < rank ? b.i16(42 + 2 * std::size_t(a)) : 1; // a 2-D image: one slice
        if (h.dims[a] < 1)
            throw fileError(path, "NIfTI dim[" + std::to_string(a + 1) + "] is " +
                                      std::to_string(h.dims[a]));
    }
    // dim[4..7] (time, then anything): the file holds that many 3-D volumes, in order.
    for (int a = 4; a <= rank; ++a) {
        const std::int64_t n = b.i16(40 + 2 * std::size_t(a));
        if (n < 1)
            throw fileError(path, "NIfTI dim[" + std::to_string(a) + "] is " + std::to_string(n));
        h.frames *= n;
    }
    h.type = niftiType(b.i16(70), path);
    h.intentCode = b.i16(68);

    // Spatial units (xyzt_units bits 0-2): 1 metre, 2 millimetre, 3 micron; 0 unknown = mm.
    const int units = static_cast<unsigned char>(bytes[123]) & 7;
    const double toMm = units == 1 ? 1000.0 : units == 3 ? 0.001 : 1.0;
    for (int a = 0; a < 3; ++a) {
        if (a >= rank) break; // a 2-D image's pixdim[3] is unused: its slice keeps 1 mm
        double v = std::fabs(double(b.f32(80 + 4 * std::size_t(a)))) * toMm;
        if (!std::isfinite(v) || v <= 0)
            throw fileError(path, "NIfTI pixdim[" + std::to_string(a + 1) +
                                      "] must be a non-zero finite number");
        h.spacing[a] = v;
    }

    const double voxOffset = b.f32(108);
    if (!std::isfinite(voxOffset) || voxOffset < 0 || voxOffset != std::floor(voxOffset) ||
        voxOffset > 1e15)
        throw fileError(path, "NIfTI vox_offset is not a whole number of bytes");
    if (!h.pair && voxOffset < 348)
        throw fileError(path, "NIfTI vox_offset " + std::to_string(voxOffset) +
                                  " lies inside the header");
    h.voxOffset = std::uint64_t(voxOffset);

    // scl_slope 0 or NaN means "no scaling".
    const double slope = b.f32(112), inter = b.f32(116);
    if (std::isfinite(slope) && slope != 0) {
        h.slope = slope;
        h.intercept = std::isfinite(inter) ? inter : 0.0;
    }
    orientation(h, b);
    const char* descrip = bytes.data() + 148;
    h.description.assign(descrip, strnlen(descrip, 80));
    return h;
}

std::vector<LabelInfo> parseLabelNames(std::string_view text, const std::string& path) {
    std::vector<LabelInfo> labels;
    std::map<int, bool> seen;
    std::size_t pos = 0;
    int lineNo = 0;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        std::string line(
            text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos));
        pos = nl == std::string_view::npos ? text.size() : nl + 1;
        ++lineNo;
        std::size_t b = line.find_first_not_of(" \t\r");
        if (b == std::string::npos || line[b] == '#') continue;
        char* end = nullptr;
        errno = 0;
        long index = std::strtol(line.c_str() + b, &end, 10);
        if (end == line.c_str() + b || errno != 0 || (*end != ' ' && *end != '\t'))
            throw fileError(path, "line " + std::to_string(lineNo) + " is not 'index name'");
        if (index < 0 || index > 65535)
            throw fileError(path, "line " + std::to_string(lineNo) + ": label index " +
                                      std::to_string(index) + " is not 0..65535");
        std::string rest(end);
        std::size_t nb = rest.find_first_not_of(" \t");
        std::size_t ne = nb == std::string::npos ? nb : rest.find_first_of(" \t\r", nb);
        if (nb == std::string::npos)
            throw fileError(path, "line " + std::to_string(lineNo) + " has no label name");
        if (seen[int(index)])
            throw fileError(path, "label " + std::to_string(index) + " is named twice");
        seen[int(index)] = true;
        LabelInfo label;
        label.value = std::uint16_t(index);
        label.name = rest.substr(nb, ne == std::string::npos ? std::string::npos : ne - nb);
        labels.push_back(label);
    }
    return labels;
}

std::array<std::array<std::uint8_t, 3>, 256> parseMricronLut(std::string_view bytes,
                                                             const std::string& path) {
    if (bytes.size() != 768)
        throw fileError(path, "an MRIcron colour table has 768 bytes, this one has " +
                                  std::to_string(bytes.size()));
    std::array<std::array<std::uint8_t, 3>, 256> lut{};
    for (std::size_t i = 0; i < 256; ++i)
        for (std::size_t c = 0; c < 3; ++c)
            lut[i][c] = static_cast<std::uint8_t>(bytes[c * 256 + i]);
    return lut;
}

VoxelLayout niftiLayout(const std::string& path, bool noLabels) {
    const std::uint64_t fileSize = regularFileSize(path);
    const bool gz = hasGzipMagic(path);
    const std::string head =
        gz ? readGzipPrefix(path, 0, kNiftiHeaderBytes) : readFileBytes(path, 0, kNiftiHeaderBytes);
    if (gz && head.size() < kNiftiHeaderBytes)
        throw fileError(path, "gzip stream ends inside the NIfTI header (truncated file?)");
    const NiftiHeader h = parseNiftiHeader(head, path);

    VoxelLayout layout = layoutFromHeader(h, path, "nifti-1");
    std::string name = withoutGz(path);
    auto slash = name.find_last_of('/');
    name = name.substr(slash == std::string::npos ? 0 : slash + 1);
    for (const char* ext : {".nii", ".hdr"})
        if (endsWith(lowerCase(name), ext)) name.resize(name.size() - 4);
    layout.info.name = name;

    layout.dataPath = path;
    std::uint64_t dataFileSize = fileSize;
    if (h.pair) {
        // ni1: the voxels live in X.img (or X.img.gz) beside X.hdr.
        std::string base = withoutGz(path);
        if (!endsWith(lowerCase(base), ".hdr"))
            throw fileError(path,
                            "NIfTI magic ni1 means a .hdr/.img pair, but this file is not a .hdr");
        base.resize(base.size() - 4);
        if (fileExists(base + ".img"))
            layout.dataPath = base + ".img";
        else if (fileExists(base + ".img.gz"))
            layout.dataPath = base + ".img.gz";
        else
            throw fileError(path,
                            "the image file " + base + ".img of this .hdr/.img pair is missing");
        dataFileSize = regularFileSize(layout.dataPath);
    }
    const bool dataGz = h.pair ? hasGzipMagic(layout.dataPath) : gz;
    layout.encoding = dataGz ? Encoding::Gzip : Encoding::Raw;
    if (dataGz) {
        layout.dataOffset = 0;
        layout.streamSkip = h.voxOffset;
    } else {
        if (h.voxOffset > dataFileSize)
            throw fileError(layout.dataPath, "NIfTI vox_offset " + std::to_string(h.voxOffset) +
                                                 " is past the end of the file");
        layout.dataOffset = h.voxOffset;
    }

    if (noLabels) return layout;
    // Labels: the header's intent says so (NIFTI_INTENT_LABEL), or MRIcron's name and colour
    // files lie beside it.
    if (h.intentCode == kNiftiIntentLabel) layout.info.kind = VolumeKind::Label;
    const std::string base = withoutGz(path);
    const std::string txt = base + ".txt", lut = base + ".lut";
    const bool hasTxt = fileExists(txt), hasLut = fileExists(lut);
    if (!hasTxt && !hasLut) return layout;
    layout.info.kind = VolumeKind::Label;
    std::array<std::array<std::uint8_t, 3>, 256> colours{};
    if (hasLut) {
        if (regularFileSize(lut) != 768)
            throw fileError(lut, "an MRIcron colour table has 768 bytes, this one has " +
                                     std::to_string(regularFileSize(lut)));
        colours = parseMricronLut(readFileBytes(lut, 0, 768), lut);
    }
    if (hasTxt) {
        const std::uint64_t size = regularFileSize(txt);
        if (size > (std::uint64_t(16) << 20))
            throw fileError(txt, "label name file is larger than 16 MB");
        layout.info.labels = parseLabelNames(readFileBytes(txt, 0, std::size_t(size)), txt);
    } else {
        for (int v = 1; v < 256; ++v) {
            LabelInfo label;
            label.value = std::uint16_t(v);
            layout.info.labels.push_back(label);
        }
    }
    for (LabelInfo& label : layout.info.labels)
        label.rgba = hasLut && label.value < 256
                         ? std::array<std::uint8_t, 4>{{colours[label.value][0],
                                                        colours[label.value][1],
                                                        colours[label.value][2], 255}}
                         : labelPaletteColor(label.value);
    return layout;
}

} // namespace svr
