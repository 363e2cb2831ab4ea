#include "phantoms/phantom.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/args.h"
#include "core/error.h"
#include "phantoms/scene_phantom.h"

namespace svr {

Phantom::Phantom(std::string kindName, VolumeInfo info, std::uint64_t seed)
    : mInfo(std::move(info)), mKindName(std::move(kindName)), mSeed(seed) {}

void Phantom::readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) {
    const std::string what = "phantom:" + mKindName;
    if (count < 0 || z0 < 0 || z0 + count > mInfo.dims[2])
        throw Error(what + ": slices [" + std::to_string(z0) + ", " + std::to_string(z0 + count) +
                    ") are outside the volume's " + std::to_string(mInfo.dims[2]) + " slices");
    if (z0 < mNextZ)
        throw Error(what + ": slice " + std::to_string(z0) + " read after slice " +
                    std::to_string(mNextZ - 1) + " without rewind()");
    const std::int64_t slice = mInfo.sliceVoxels();
    for (std::int64_t i = 0; i < count; ++i)
        renderSlice(z0 + i, out + i * slice);
    mNextZ = z0 + count;
}

void Phantom::sliceAt(std::int64_t z, std::uint16_t* out) const {
    if (z < 0 || z >= mInfo.dims[2])
        throw Error("phantom:" + mKindName + ": slice " + std::to_string(z) + " is outside the volume's " +
                    std::to_string(mInfo.dims[2]) + " slices");
    renderSlice(z, out);
}

std::uint64_t Phantom::sourceBytes() const {
    return std::uint64_t(mInfo.voxelCount()) * (mInfo.storedBits == 8 ? 1u : 2u);
}

const std::vector<std::string>& phantomNames() {
    static const std::vector<std::string> names = {"ct", "labels", "sheets", "shells"};
    return names;
}

static std::string validNames() {
    std::string list;
    for (const auto& n : phantomNames())
        list += (list.empty() ? "" : ", ") + n;
    return list + " (\"statues\" is labels)";
}

PhantomPtr createPhantom(const std::string& name, std::array<std::int64_t, 3> dims,
                         std::uint64_t seed) {
    auto make = [&]() -> PhantomPtr {
        if (name == "ct") return phantoms::makeCtPhantom(dims, seed);
        if (name == "labels" || name == "statues") return phantoms::makeLabelPhantom(dims, seed);
        if (name == "sheets") return phantoms::makeSheetPhantom(dims, seed);
        if (name == "shells") return phantoms::makeShellPhantom(dims, seed);
        return nullptr;
    };
    VolumeInfo probe;
    probe.dims = dims;
    validate(probe, "phantom '" + name + "'");
    PhantomPtr phantom = make();
    if (!phantom) throw Error("unknown phantom '" + name + "' (valid: " + validNames() + ")");
    return phantom;
}

VolumeSourcePtr makePhantom(const std::string& name, std::array<std::int64_t, 3> dims,
                            std::uint64_t seed) {
    return createPhantom(name, dims, seed);
}

bool isPhantomSpec(const std::string& text) {
    return text.rfind("phantom:", 0) == 0;
}

PhantomPtr createPhantomFromSpec(const std::string& spec) {
    const std::string form =
        " (expected phantom:NAME:WxHxD[:SEED], NAME one of " + validNames() + ")";
    if (!isPhantomSpec(spec)) throw Error("'" + spec + "' is not a phantom spec" + form);
    std::vector<std::string> parts;
    std::size_t start = 0;
    for (;;) {
        std::size_t colon = spec.find(':', start);
        parts.push_back(spec.substr(start, colon - start));
        if (colon == std::string::npos) break;
        start = colon + 1;
    }
    if (parts.size() < 3 || parts.size() > 4)
        throw Error("phantom spec '" + spec + "': wrong number of fields" + form);
    const std::string what = "phantom spec '" + spec + "'";
    auto dimList = parseIntList(parts[2], 3, what + " size");
    std::uint64_t seed = 1;
    if (parts.size() == 4) {
        std::int64_t s = parseInteger(parts[3], what + " seed");
        if (s < 0) throw Error(what + ": seed must be 0 or more");
        seed = std::uint64_t(s);
    }
    try {
        return createPhantom(parts[1], {dimList[0], dimList[1], dimList[2]}, seed);
    } catch (const Error& e) {
        throw Error(what + ": " + e.what());
    }
}

VolumeSourcePtr makePhantomFromSpec(const std::string& spec) {
    return createPhantomFromSpec(spec);
}

namespace phantoms {

ScenePhantom::ScenePhantom(std::string kindName, VolumeInfo info, std::uint64_t seed,
                           std::vector<Solid> solids)
    : Phantom(std::move(kindName), std::move(info), seed), mSolids(std::move(solids)) {}

void ScenePhantom::renderSlice(std::int64_t z, std::uint16_t* out) const {
    const std::int64_t w = mInfo.dims[0], h = mInfo.dims[1];
    std::memset(out, 0, std::size_t(w * h) * sizeof(std::uint16_t));
    const double zc = double(z) + 0.5;
    Runs runs;
    for (const Solid& s : mSolids) {
        if (zc < s.boxLo.z || zc > s.boxHi.z) continue;
        // Rows whose centre can lie inside the solid's bounds.
        auto y0 = std::max<std::int64_t>(0, std::int64_t(std::floor(s.boxLo.y)));
        auto y1 = std::min<std::int64_t>(h, std::int64_t(std::ceil(s.boxHi.y)) + 1);
        for (std::int64_t y = y0; y < y1; ++y) {
            rowRuns(s, double(y) + 0.5, zc, w, runs);
            std::uint16_t* row = out + y * w;
            for (int r = 0; r < runs.count; ++r)
                std::fill(row + runs.begin[r], row + runs.end[r], s.value);
        }
    }
}

float ScenePhantom::truthAt(Vec3 p) const {
    D3 q{p.x, p.y, p.z};
    for (auto it = mSolids.rbegin(); it != mSolids.rend(); ++it)
        if (contains(*it, q)) return float(it->value);
    return 0.f;
}

Layout::Layout(std::array<std::int64_t, 3> dims)
    : w(double(dims[0])), h(double(dims[1])), d(double(dims[2])),
      s(double(std::min({dims[0], dims[1], dims[2]}))) {}

double Layout::snap(double f, double extent) const {
    double c = std::floor(f * extent) + 0.5;
    return std::min(c, extent - 0.5);
}

} // namespace phantoms

} // namespace svr
