#include "readers/nrrd_reader.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <map>
#include <set>
#include <vector>

#include "core/error.h"
#include "core/patient_frame.h"
#include "readers/file_io.h"

namespace svr {
namespace {

constexpr std::size_t kMaxHeaderBytes = std::size_t(16) << 20; // 65535 labels fit easily

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && (s[b] == ' ' || s[b] == '\t'))
        ++b;
    while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t'))
        --e;
    return std::string(s.substr(b, e - b));
}

std::vector<std::string> words(const std::string& s) {
    std::vector<std::string> out;
    std::size_t i = 0;
    while (i < s.size()) {
        while (i < s.size() && (s[i] == ' ' || s[i] == '\t'))
            ++i;
        std::size_t j = i;
        while (j < s.size() && s[j] != ' ' && s[j] != '\t')
            ++j;
        if (j > i) out.push_back(s.substr(i, j - i));
        i = j;
    }
    return out;
}

class Parser {
public:
    explicit Parser(const std::string& path) : mPath(path) {}

    [[noreturn]] void fail(const std::string& problem) const { throw fileError(mPath, problem); }

    std::int64_t integer(const std::string& text, const std::string& field) const {
        errno = 0;
        char* end = nullptr;
        long long v = std::strtoll(text.c_str(), &end, 10);
        if (text.empty() || errno != 0 || *end != 0)
            fail("field '" + field + "': '" + text + "' is not an integer");
        return v;
    }

    // NRRD writes unknown values as "nan"; callers decide what that means.
    double number(const std::string& text, const std::string& field) const {
        errno = 0;
        char* end = nullptr;
        double v = std::strtod(text.c_str(), &end);
        if (text.empty() || end == text.c_str() || *end != 0 ||
            (errno != 0 && std::isfinite(v) && v != 0))
            fail("field '" + field + "': '" + text + "' is not a number");
        return v;
    }

    // "(x,y,z)" -> three finite numbers.
    std::array<double, 3> vector3(const std::string& text, const std::string& field) const {
        if (text.size() < 2 || text.front() != '(' || text.back() != ')')
            fail("field '" + field + "': '" + text + "' is not a vector like (1,0,0)");
        std::string inner = text.substr(1, text.size() - 2);
        std::vector<std::string> parts;
        std::size_t start = 0;
        for (std::size_t i = 0; i <= inner.size(); ++i) {
            if (i == inner.size() || inner[i] == ',') {
                parts.push_back(trim(std::string_view(inner).substr(start, i - start)));
                start = i + 1;
            }
        }
        if (parts.size() != 3)
            fail("field '" + field + "': vectors must have 3 components, got '" + text + "'");
        std::array<double, 3> v{};
        for (int k = 0; k < 3; ++k) {
            v[k] = number(parts[k], field);
            if (!std::isfinite(v[k])) fail("field '" + field + "': '" + text + "' is not finite");
        }
        return v;
    }

    // Splits "(1,0,0) none ( 0, 1, 0 )" into vectors and "none".
    std::vector<std::string> vectorList(const std::string& text, const std::string& field) const {
        std::vector<std::string> out;
        std::size_t i = 0;
        while (i < text.size()) {
            if (text[i] == ' ' || text[i] == '\t') {
                ++i;
            } else if (text[i] == '(') {
                std::size_t close = text.find(')', i);
                if (close == std::string::npos) fail("field '" + field + "': unclosed '('");
                std::string inner;
                for (std::size_t k = i; k <= close; ++k)
                    if (text[k] != ' ' && text[k] != '\t') inner += text[k];
                out.push_back(inner);
                i = close + 1;
            } else {
                std::size_t j = i;
                while (j < text.size() && text[j] != ' ' && text[j] != '\t')
                    ++j;
                std::string word = text.substr(i, j - i);
                if (word != "none")
                    fail("field '" + field + "': expected a vector or none, got '" + word + "'");
                out.push_back(word);
                i = j;
            }
        }
        return out;
    }

private:
    const std::string& mPath;
};

VoxelType nrrdType(const std::string& raw, const Parser& p) {
    std::string t;
    for (char c : lowerCase(raw))
        if (c != ' ' || (!t.empty() && t.back() != ' ')) t += c;
    // The type names of the NRRD format's definition, each with its synonyms.
    static const std::map<std::string, VoxelType> types = {
        {"uchar", VoxelType::UInt8},
        {"unsigned char", VoxelType::UInt8},
        {"uint8", VoxelType::UInt8},
        {"uint8_t", VoxelType::UInt8},
        {"signed char", VoxelType::Int8},
        {"int8", VoxelType::Int8},
        {"int8_t", VoxelType::Int8},
        {"short", VoxelType::Int16},
        {"short int", VoxelType::Int16},
        {"signed short", VoxelType::Int16},
        {"signed short int", VoxelType::Int16},
        {"int16", VoxelType::Int16},
        {"int16_t", VoxelType::Int16},
        {"ushort", VoxelType::UInt16},
        {"unsigned short", VoxelType::UInt16},
        {"unsigned short int", VoxelType::UInt16},
        {"uint16", VoxelType::UInt16},
        {"uint16_t", VoxelType::UInt16},
        {"int", VoxelType::Int32},
        {"signed int", VoxelType::Int32},
        {"int32", VoxelType::Int32},
        {"int32_t", VoxelType::Int32},
        {"uint", VoxelType::UInt32},
        {"unsigned int", VoxelType::UInt32},
        {"uint32", VoxelType::UInt32},
        {"uint32_t", VoxelType::UInt32},
        {"longlong", VoxelType::Int64},
        {"long long", VoxelType::Int64},
        {"long long int", VoxelType::Int64},
        {"signed long long", VoxelType::Int64},
        {"signed long long int", VoxelType::Int64},
        {"int64", VoxelType::Int64},
        {"int64_t", VoxelType::Int64},
        {"ulonglong", VoxelType::UInt64},
        {"unsigned long long", VoxelType::UInt64},
        {"unsigned long long int", VoxelType::UInt64},
        {"uint64", VoxelType::UInt64},
        {"uint64_t", VoxelType::UInt64},
        {"float", VoxelType::Float32},
        {"float32", VoxelType::Float32},
        {"double", VoxelType::Float64},
        {"float64", VoxelType::Float64}};
    auto it = types.find(t);
    if (it == types.end())
        p.fail("voxel type '" + raw +
               "' is not supported (8-, 16-, 32- and 64-bit integers, float and double)");
    return it->second;
}

// Orientation is kept in left-posterior-superior, as DICOM and most NRRD files use.
void toLps(const std::string& space, NrrdHeader& h, const Parser& p) {
    const std::string s = lowerCase(space);
    bool flipX = false, flipY = false;
    if (s == "right-anterior-superior" || s == "ras") {
        flipX = flipY = true;
    } else if (s == "left-anterior-superior" || s == "las") {
        flipY = true;
    } else if (s != "left-posterior-superior" && s != "lps" && s != "scanner-xyz" &&
               s != "3d-right-handed" && s != "3d-left-handed") {
        p.fail("space '" + space +
               "' is not supported (use left-posterior-superior or right-anterior-superior)");
    }
    for (int a = 0; a < 3; ++a) {
        if (flipX) h.directions[a][0] = 0.0 - h.directions[a][0];
        if (flipY) h.directions[a][1] = 0.0 - h.directions[a][1];
    }
    if (flipX) h.origin[0] = 0.0 - h.origin[0];
    if (flipY) h.origin[1] = 0.0 - h.origin[1];
}

void parseLabel(const std::string& key, const std::string& value, NrrdHeader& h, const Parser& p) {
    std::int64_t v = p.integer(key.substr(10), key);
    if (v < 0 || v > 65535) p.fail("key '" + key + "': label value must be 0..65535");
    LabelInfo label;
    label.value = std::uint16_t(v);
    auto bar = value.rfind('|');
    label.name = value.substr(0, bar == std::string::npos ? value.size() : bar);
    if (bar != std::string::npos) {
        std::string rgba = value.substr(bar + 1);
        std::size_t start = 0;
        for (int c = 0; c < 4; ++c) {
            std::size_t comma = rgba.find(',', start);
            if ((comma == std::string::npos) != (c == 3))
                p.fail("key '" + key + "': colour must be r,g,b,a");
            std::int64_t part =
                p.integer(trim(std::string_view(rgba).substr(start, comma - start)), key);
            if (part < 0 || part > 255)
                p.fail("key '" + key + "': colour components must be 0..255");
            label.rgba[std::size_t(c)] = std::uint8_t(part);
            start = comma + 1;
        }
    }
    h.labels.push_back(label);
}

void parseKeyValue(const std::string& key, const std::string& value, NrrdHeader& h,
                   const Parser& p) {
    if (key == "svr_kind") {
        if (value == "label")
            h.isLabel = true;
        else if (value == "scalar")
            h.isLabel = false;
        else
            p.fail("key 'svr_kind' must be label or scalar, got '" + value + "'");
    } else if (key == "svr_rescale_slope") {
        h.slope = p.number(value, key);
        if (!std::isfinite(h.slope) || h.slope == 0)
            p.fail("key 'svr_rescale_slope' must be finite and non-zero");
    } else if (key == "svr_rescale_intercept") {
        h.intercept = p.number(value, key);
        if (!std::isfinite(h.intercept)) p.fail("key 'svr_rescale_intercept' must be finite");
    } else if (key == "svr_unit") {
        h.unit = value;
    } else if (key == "svr_name") {
        h.name = value;
    } else if (key.compare(0, 10, "svr_label_") == 0) {
        parseLabel(key, value, h, p);
    }
    // Other keys belong to other programs.
}

} // namespace

namespace {

// The "field: value" lines of a header, under their canonical names.
class Fields {
public:
    explicit Fields(const Parser& p) : mP(p) {}

    void add(std::string name, std::string value) {
        // Old spellings without the space (NRRD0001..3) and "space dimension" for "space".
        static const std::map<std::string, std::string> aliases = {
            {"datafile", "data file"},   {"byteskip", "byte skip"},
            {"lineskip", "line skip"},   {"axismins", "axis mins"},
            {"axismaxs", "axis maxs"},   {"sampleunits", "sample units"},
            {"blocksize", "block size"}, {"space dimension", "space"}};
        auto alias = aliases.find(name);
        if (alias != aliases.end()) name = alias->second;
        if (!kUnderstood.count(name) && !kIgnored.count(name))
            mP.fail("unknown header field '" + name + "'");
        if (mValues.count(name)) mP.fail("field '" + name + "' appears twice");
        mValues[name] = std::move(value);
    }
    bool has(const char* name) const { return mValues.count(name) != 0; }
    const std::string& get(const char* name) const {
        auto it = mValues.find(name);
        if (it == mValues.end()) mP.fail(std::string("required field '") + name + "' is missing");
        return it->second;
    }

private:
    static inline const std::set<std::string> kUnderstood = {
        "type",      "dimension",        "sizes",        "endian", "encoding",
        "spacings",  "space directions", "space origin", "space",  "byte skip",
        "line skip", "data file"};
    // Valid NRRD fields that do not change how svr reads the voxels.
    static inline const std::set<std::string> kIgnored = {"kinds",       "content",
                                                          "min",         "max",
                                                          "old min",     "old max",
                                                          "units",       "labels",
                                                          "centers",     "centerings",
                                                          "thicknesses", "axis mins",
                                                          "axis maxs",   "measurement frame",
                                                          "space units", "sample units",
                                                          "block size",  "number"};

    const Parser& mP;
    std::map<std::string, std::string> mValues;
};

// Splits the header into fields and key/values; stops at the blank line before attached data.
void readLines(std::string_view text, NrrdHeader& h, Fields& fields, const Parser& p) {
    std::size_t pos = 0;
    bool firstLine = true;
    while (pos < text.size()) {
        std::size_t nl = text.find('\n', pos);
        std::size_t end = nl == std::string_view::npos ? text.size() : nl;
        std::string_view line = text.substr(pos, end - pos);
        pos = nl == std::string_view::npos ? text.size() : nl + 1;
        if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
        if (firstLine) {
            firstLine = false;
            if (line.size() != 8)
                p.fail("not an NRRD file (the first line must be exactly NRRD000x)");
            continue;
        }
        if (line.empty()) {
            h.endedAtBlankLine = true;
            break;
        }
        for (char c : line)
            if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
                p.fail("binary bytes inside the header (is the blank line before the data "
                       "missing?)");
        if (line[0] == '#') continue;
        std::size_t colon = line.find(':');
        if (colon == std::string_view::npos || colon == 0)
            p.fail("header line '" + std::string(line.substr(0, 60)) +
                   "' is neither 'field: value' nor 'key:=value'");
        if (colon + 1 < line.size() && line[colon + 1] == '=')
            parseKeyValue(std::string(line.substr(0, colon)), std::string(line.substr(colon + 2)),
                          h, p);
        else
            fields.add(lowerCase(trim(line.substr(0, colon))), trim(line.substr(colon + 1)));
    }
    h.headerBytes = pos;
}

// Dims, spacing, directions and origin.
void parseGeometry(const Fields& f, NrrdHeader& h, const Parser& p) {
    const std::int64_t dimension = p.integer(f.get("dimension"), "dimension");
    if (dimension < 2 || dimension > 4)
        p.fail("dimension " + std::to_string(dimension) +
               " is not supported (2: one slice, 3: a volume, 4: a series of volumes)");
    std::vector<std::string> sizes = words(f.get("sizes"));
    if (std::int64_t(sizes.size()) != dimension)
        p.fail("'sizes' has " + std::to_string(sizes.size()) + " values for dimension " +
               std::to_string(dimension));
    std::vector<std::int64_t> size;
    for (const auto& s : sizes) {
        size.push_back(p.integer(s, "sizes"));
        if (size.back() < 1) p.fail("'sizes' must be positive, got " + s);
    }
    // Several values per voxel (an axis of RGB colours, vectors, matrices: any kind but the
    // domain kinds, a list or a stub) are not one scalar, on whichever axis they lie.
    if (f.has("kinds")) {
        const std::vector<std::string> kinds = words(f.get("kinds"));
        if (std::int64_t(kinds.size()) != dimension)
            p.fail("'kinds' has " + std::to_string(kinds.size()) + " values for dimension " +
                   std::to_string(dimension));
        static const std::set<std::string> oneValue = {"domain", "space", "time", "list",
                                                       "stub",   "scalar", "???",  "none"};
        for (std::size_t a = 0; a < kinds.size(); ++a)
            if (size[a] > 1 && !oneValue.count(lowerCase(kinds[a])))
                p.fail(std::to_string(size[a]) + " values per voxel (kinds: " + kinds[a] +
                       ") are not supported: svr renders one scalar per voxel");
    }
    // The spatial axes among the file's axes: 4-D data has a size-1 first axis, or a last axis
    // of volumes (time, a list).
    std::size_t first = 0;
    const std::size_t spatial = dimension == 2 ? 2 : 3;
    if (dimension == 4) {
        if (size[0] == 1)
            first = 1;
        else
            h.frames = size[3];
    }
    for (std::size_t a = 0; a < 3; ++a) {
        h.dims[a] = a < spatial ? size[first + a] : 1;
        if (h.dims[a] > kMaxVolumeSide)
            p.fail("'sizes' gives " + std::to_string(h.dims[a]) + " voxels along axis " +
                   std::to_string(first + a) + "; svr reads at most " +
                   std::to_string(kMaxVolumeSide) + " a side");
    }
    if (f.has("spacings")) {
        std::vector<std::string> sp = words(f.get("spacings"));
        if (std::int64_t(sp.size()) != dimension)
            p.fail("'spacings' needs " + std::to_string(dimension) + " values");
        for (std::size_t a = 0; a < spatial; ++a) {
            double v = p.number(sp[first + a], "spacings");
            if (std::isnan(v)) v = 1.0; // unknown
            if (!std::isfinite(v) || v == 0) p.fail("'spacings' must be finite and non-zero");
            h.spacing[a] = std::fabs(v);
        }
    }
    if (f.has("space directions")) {
        std::vector<std::string> dirs = p.vectorList(f.get("space directions"), "space directions");
        if (std::int64_t(dirs.size()) != dimension)
            p.fail("'space directions' needs " + std::to_string(dimension) + " entries");
        for (std::size_t a = 0; a < spatial; ++a) {
            const std::string& d = dirs[first + a];
            if (d == "none") p.fail("'space directions' is none for a spatial axis");
            std::array<double, 3> v = p.vector3(d, "space directions");
            double norm = length(v);
            if (!(norm > 0) || !std::isfinite(norm))
                p.fail("'space directions' has a zero or infinite vector");
            h.spacing[a] = norm;
            for (std::size_t k = 0; k < 3; ++k)
                h.directions[a][k] = v[k] / norm;
        }
        if (spatial == 2) { // the slice's normal, right-handed
            const Vector3d n = cross(h.directions[0], h.directions[1]);
            const double norm = length(n);
            if (!(norm > 1e-9)) p.fail("'space directions' of the two axes are parallel");
            for (std::size_t k = 0; k < 3; ++k)
                h.directions[2][k] = n[k] / norm;
        }
    }
    if (f.has("space origin")) h.origin = p.vector3(f.get("space origin"), "space origin");
    if (f.has("space") && f.get("space") != "3") toLps(f.get("space"), h, p);
}

// Type, byte order, encoding, skips and the data file.
void parseStorage(const Fields& f, NrrdHeader& h, const Parser& p) {
    h.type = nrrdType(f.get("type"), p);
    if (f.has("endian")) {
        std::string e = lowerCase(f.get("endian"));
        if (e != "little" && e != "big")
            p.fail("'endian' must be little or big, got '" + f.get("endian") + "'");
        h.order = e == "big" ? ByteOrder::Big : ByteOrder::Little;
        h.hasEndian = true;
    } else if (bytesPerVoxel(h.type) > 1) {
        p.fail("field 'endian' is missing (needed for " + std::string(toString(h.type)) + " data)");
    }
    std::string encoding = lowerCase(f.get("encoding"));
    if (encoding == "raw")
        h.encoding = Encoding::Raw;
    else if (encoding == "gzip" || encoding == "gz")
        h.encoding = Encoding::Gzip;
    else
        p.fail("encoding '" + encoding + "' is not supported (use raw or gzip)");

    if (f.has("byte skip")) h.byteSkip = p.integer(f.get("byte skip"), "byte skip");
    if (h.byteSkip < -1) p.fail("'byte skip' must be -1 or more");
    if (h.byteSkip == -1 && h.encoding != Encoding::Raw)
        p.fail("'byte skip: -1' is allowed with raw encoding only");
    if (f.has("line skip") && p.integer(f.get("line skip"), "line skip") != 0)
        p.fail("'line skip' is not supported");
    if (f.has("data file")) {
        const std::string& df = f.get("data file");
        if (df == "LIST" || df.find('%') != std::string::npos)
            p.fail("data split over several files ('data file: " + df + "') is not supported");
        h.dataFile = df;
    }
}

} // namespace

NrrdHeader parseNrrdHeader(std::string_view text, const std::string& path) {
    Parser p(path);
    NrrdHeader h;
    if (text.size() < 8 || text.substr(0, 7) != "NRRD000" || text[7] < '1' || text[7] > '5')
        p.fail("not an NRRD file (it does not start with NRRD0001..NRRD0005)");
    h.version = text[7] - '0';
    Fields fields(p);
    readLines(text, h, fields, p);
    parseStorage(fields, h, p);
    parseGeometry(fields, h, p);
    return h;
}

VoxelLayout nrrdLayout(const std::string& path) {
    const std::uint64_t fileSize = regularFileSize(path);
    // Read just enough for the header: attached data may be gigabytes.
    std::string text;
    NrrdHeader h;
    for (std::size_t want = 1 << 16;; want *= 4) {
        text = readFileBytes(path, 0, std::min<std::size_t>(want, kMaxHeaderBytes));
        const bool whole = text.size() >= fileSize;
        // Parse complete lines only, so a line cut at the end of the read is not misread.
        std::string_view lines = text;
        if (!whole && lines.find('\n') != std::string_view::npos)
            lines = lines.substr(0, lines.rfind('\n') + 1);
        h = parseNrrdHeader(lines, path);
        if (h.endedAtBlankLine || whole) break;
        if (text.size() >= kMaxHeaderBytes)
            throw fileError(path, "NRRD header is larger than 16 MB");
    }
    VoxelLayout layout = layoutFromHeader(h, path, "nrrd");
    layout.encoding = h.encoding;
    layout.info.kind = h.isLabel ? VolumeKind::Label : VolumeKind::Scalar;
    layout.info.labels = h.labels;
    layout.info.mapping.unit = h.unit;
    layout.info.name = h.name;

    std::uint64_t start = 0;
    if (h.dataFile.empty()) {
        if (!h.endedAtBlankLine)
            throw fileError(
                path, "NRRD header names no data file and has no blank line before attached data");
        layout.dataPath = path;
        start = h.headerBytes;
    } else {
        layout.dataPath = confinedDataPath(path, h.dataFile);
    }
    if (h.byteSkip == -1) {
        // The voxels (every volume of a series) are the last bytes of the data file.
        std::uint64_t dataSize = regularFileSize(layout.dataPath);
        VolumeInfo probe = layout.info;
        validate(probe, path);
        const std::uint64_t all = layout.dataBytes() * std::uint64_t(layout.frames);
        if (all / std::uint64_t(layout.frames) != layout.dataBytes() || all > dataSize - start)
            throw fileError(path, "data file is smaller than the " + std::to_string(all) +
                                      " bytes of voxel data the header describes");
        layout.dataOffset = dataSize - all;
    } else if (h.encoding == Encoding::Raw) {
        layout.dataOffset = start + std::uint64_t(h.byteSkip);
    } else {
        layout.dataOffset = start;
        layout.streamSkip = std::uint64_t(h.byteSkip);
    }
    return layout;
}

} // namespace svr
