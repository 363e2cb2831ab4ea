#include "store/dataset_metadata.h"

#include <cmath>
#include <limits>

#include "core/error.h"

namespace svr {

namespace {

using nlohmann::json;

// Every getter names the field it failed on, so a malformed record says where.
class Reader {
public:
    explicit Reader(std::string path) : mPath(std::move(path)) {}

    const json& at(const json& j, const char* key) const {
        if (!j.is_object() || !j.contains(key)) fail(std::string("missing field '") + key + "'");
        return j.at(key);
    }
    [[noreturn]] void fail(const std::string& what) const {
        throw Error("dataset metadata: " + mPath + ": " + what);
    }
    std::int64_t integer(const json& v, std::int64_t lo, std::int64_t hi) const {
        if (!v.is_number_integer()) fail("expected an integer");
        if (v.is_number_unsigned() && v.get<std::uint64_t>() > std::uint64_t(hi))
            fail("integer out of range");
        std::int64_t x = v.get<std::int64_t>();
        if (x < lo || x > hi) fail("integer " + std::to_string(x) + " out of range");
        return x;
    }
    std::uint64_t unsignedInt(const json& v) const {
        if (v.is_number_unsigned()) return v.get<std::uint64_t>();
        if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return v.get<std::uint64_t>();
        fail("expected a non-negative integer");
    }
    double real(const json& v) const {
        if (!v.is_number()) fail("expected a number");
        double x = v.get<double>();
        if (!std::isfinite(x)) fail("expected a finite number");
        return x;
    }
    std::string text(const json& v) const {
        if (!v.is_string()) fail("expected a string");
        return v.get<std::string>();
    }
    const json& array(const json& v, std::size_t minSize, std::size_t maxSize) const {
        if (!v.is_array() || v.size() < minSize || v.size() > maxSize)
            fail("expected an array of " + std::to_string(minSize) + ".." +
                 std::to_string(maxSize) + " elements");
        return v;
    }
    Reader sub(const std::string& name) const { return Reader(mPath + "." + name); }

private:
    std::string mPath;
};

template <std::size_t N>
std::array<double, N> reals(const Reader& r, const json& v) {
    r.array(v, N, N);
    std::array<double, N> out{};
    for (std::size_t i = 0; i < N; ++i) out[i] = r.real(v[i]);
    return out;
}

std::array<std::int64_t, 3> ints3(const Reader& r, const json& v, std::int64_t lo, std::int64_t hi) {
    r.array(v, 3, 3);
    return {r.integer(v[0], lo, hi), r.integer(v[1], lo, hi), r.integer(v[2], lo, hi)};
}

json volumeToJson(const VolumeInfo& v) {
    json labels = json::array();
    for (const LabelInfo& l : v.labels)
        labels.push_back({{"value", l.value}, {"name", l.name}, {"rgba", l.rgba}});
    return {{"dims", v.dims},
            {"spacing", v.spacing},
            {"origin", v.origin},
            {"directions", v.directions},
            {"sourceType", toString(v.sourceType)},
            {"sourceOrder", toString(v.sourceOrder)},
            {"kind", toString(v.kind)},
            {"storedBits", v.storedBits},
            {"mapping",
             {{"slope", v.mapping.slope}, {"intercept", v.mapping.intercept}, {"unit", v.mapping.unit}}},
            {"labels", labels},
            {"name", v.name}};
}

VolumeInfo volumeFromJson(const Reader& r, const json& j) {
    VolumeInfo v;
    v.dims = ints3(r.sub("dims"), r.at(j, "dims"), 1, 1 << 20);
    v.spacing = reals<3>(r.sub("spacing"), r.at(j, "spacing"));
    v.origin = reals<3>(r.sub("origin"), r.at(j, "origin"));
    const json& d = r.sub("directions").array(r.at(j, "directions"), 3, 3);
    for (int a = 0; a < 3; ++a) v.directions[a] = reals<3>(r.sub("directions"), d[a]);
    try {
        v.sourceType = parseVoxelType(r.text(r.at(j, "sourceType")));
        v.kind = parseVolumeKind(r.text(r.at(j, "kind")));
    } catch (const Error& e) {
        r.fail(e.what());
    }
    std::string order = r.text(r.at(j, "sourceOrder"));
    if (order != "little" && order != "big") r.fail("sourceOrder must be little or big");
    v.sourceOrder = order == "little" ? ByteOrder::Little : ByteOrder::Big;
    v.storedBits = int(r.integer(r.at(j, "storedBits"), 8, 16));
    if (v.storedBits != 8 && v.storedBits != 16) r.fail("storedBits must be 8 or 16");
    const json& m = r.at(j, "mapping");
    Reader rm = r.sub("mapping");
    v.mapping.slope = rm.real(rm.at(m, "slope"));
    v.mapping.intercept = rm.real(rm.at(m, "intercept"));
    v.mapping.unit = rm.text(rm.at(m, "unit"));
    Reader rl = r.sub("labels");
    for (const json& l : rl.array(r.at(j, "labels"), 0, 65536)) {
        LabelInfo info;
        info.value = std::uint16_t(rl.integer(rl.at(l, "value"), 0, 65535));
        info.name = rl.text(rl.at(l, "name"));
        const json& rgba = rl.array(rl.at(l, "rgba"), 4, 4);
        for (int c = 0; c < 4; ++c) info.rgba[c] = std::uint8_t(rl.integer(rgba[c], 0, 255));
        v.labels.push_back(info);
    }
    v.name = r.text(r.at(j, "name"));
    return v;
}

json geometryToJson(const LevelGeometry& g) {
    json voxels = json::array(), bricks = json::array();
    for (int l = 0; l < g.levelCount; ++l) {
        voxels.push_back(g.voxels[l]);
        bricks.push_back(g.bricks[l]);
    }
    return {{"brickEdge", g.brickEdge}, {"levelCount", g.levelCount}, {"voxels", voxels},
            {"bricks", bricks}};
}

LevelGeometry geometryFromJson(const Reader& r, const json& j) {
    LevelGeometry g;
    g.brickEdge = int(r.integer(r.at(j, "brickEdge"), 1, 4096));
    g.levelCount = int(r.integer(r.at(j, "levelCount"), 1, kMaxLevels));
    const auto n = std::size_t(g.levelCount);
    const json& voxels = r.sub("voxels").array(r.at(j, "voxels"), n, n);
    const json& bricks = r.sub("bricks").array(r.at(j, "bricks"), n, n);
    for (std::size_t l = 0; l < n; ++l) {
        g.voxels[l] = ints3(r.sub("voxels"), voxels[l], 1, 1 << 20);
        g.bricks[l] = ints3(r.sub("bricks"), bricks[l], 1, 1 << 20);
    }
    return g;
}

} // namespace

nlohmann::json DatasetMetadata::toJson() const {
    json levelArray = json::array();
    for (const LevelSummary& s : levels) {
        json bytes = json::object();
        for (int m = 0; m < kMethodCount; ++m) bytes[toString(Method(m))] = s.storedBytes[m];
        levelArray.push_back({{"bricks", s.bricks},
                              {"uniformBricks", s.uniformBricks},
                              {"splitFraction", s.splitFraction},
                              {"storedBytes", bytes}});
    }
    return {{"formatVersion", formatVersion},
            {"volume", volumeToJson(volume)},
            {"geometry", geometryToJson(geometry)},
            {"histogram", histogram},
            {"minStored", minStored},
            {"maxStored", maxStored},
            {"levels", levelArray},
            {"build", build}};
}

DatasetMetadata DatasetMetadata::fromJson(const nlohmann::json& j) {
    Reader r("");
    if (!j.is_object()) r.fail("not a JSON object");
    DatasetMetadata m;
    m.formatVersion = int(r.sub("formatVersion").integer(r.at(j, "formatVersion"), 0, 1 << 30));
    m.volume = volumeFromJson(r.sub("volume"), r.at(j, "volume"));
    m.geometry = geometryFromJson(r.sub("geometry"), r.at(j, "geometry"));
    Reader rh = r.sub("histogram");
    for (const json& b : rh.array(r.at(j, "histogram"), 0, 65536)) m.histogram.push_back(rh.unsignedInt(b));
    m.minStored = std::uint32_t(r.sub("minStored").integer(r.at(j, "minStored"), 0, 65535));
    m.maxStored = std::uint32_t(r.sub("maxStored").integer(r.at(j, "maxStored"), 0, 65535));
    Reader rl = r.sub("levels");
    for (const json& l : rl.array(r.at(j, "levels"), 0, kMaxLevels)) {
        LevelSummary s;
        s.bricks = rl.integer(rl.at(l, "bricks"), 0, std::numeric_limits<std::int64_t>::max());
        s.uniformBricks =
            rl.integer(rl.at(l, "uniformBricks"), 0, std::numeric_limits<std::int64_t>::max());
        s.splitFraction = rl.real(rl.at(l, "splitFraction"));
        const json& bytes = rl.at(l, "storedBytes");
        for (int mth = 0; mth < kMethodCount; ++mth)
            s.storedBytes[mth] = rl.unsignedInt(rl.at(bytes, toString(Method(mth))));
        m.levels.push_back(s);
    }
    m.build = j.contains("build") ? j.at("build") : json();
    return m;
}

} // namespace svr
