// The "sheets" phantom: one-voxel-thick sheets, thin-walled tubes and one-voxel rods, axis-aligned
// and oblique, on a zero background, each with its own value. It tests what coarse levels do to
// features thinner than their voxels. Sheet thickness along the normal n is max|n_i|, which puts
// exactly one voxel of the sheet on every line along its dominant axis.
#include <algorithm>
#include <cmath>

#include "phantoms/scene_phantom.h"

namespace svr::phantoms {

namespace {

Solid sheet(D3 centre, D3 normal, double halfSize, std::uint16_t value) {
    double len = std::sqrt(dot(normal, normal));
    double thick = std::max({std::fabs(normal.x), std::fabs(normal.y), std::fabs(normal.z)}) / len;
    return makeBox(centre, {halfSize, halfSize, thick / 2}, axisRot(normal), value);
}

// A tube whose wall is one voxel thick around radius r.
Solid tube(D3 centre, D3 axis, double r, double halfLength, std::uint16_t value) {
    return makeCylinder(centre, r + 0.5, halfLength, axisRot(axis), value, std::max(0.0, r - 0.5));
}

} // namespace

PhantomPtr makeSheetPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed) {
    Layout L(dims);
    const double s = L.s;
    const Rot id = identityRot();
    std::vector<Solid> v;
    // Axis-aligned sheets sit on a layer of voxel centres: exactly one voxel thick.
    v.push_back(makeBox({L.snap(0.2, L.w), L.h / 2, L.d / 2}, {0.5, 0.35 * s, 0.35 * s}, id, 250));
    v.push_back(makeBox({L.w / 2, L.snap(0.8, L.h), L.d / 2}, {0.35 * s, 0.5, 0.35 * s}, id, 225));
    v.push_back(makeBox({L.w / 2, L.h / 2, L.snap(0.15, L.d)}, {0.4 * s, 0.4 * s, 0.5}, id, 200));
    v.push_back(sheet(L.at(0.5, 0.5, 0.5), {1, 1, 0}, 0.3 * s, 175));
    v.push_back(sheet(L.at(0.6, 0.4, 0.6), {1, 2, 3}, 0.25 * s, 150));
    v.push_back(sheet(L.at(0.5, 0.5, 0.75), {0.1, 0, 1}, 0.3 * s, 125));
    v.push_back(sheet(L.at(0.35, 0.6, 0.35), {1, -1, 1}, 0.2 * s, 100));
    v.push_back(tube(L.at(0.5, 0.25, 0.8), {1, 0, 0}, 0.06 * s, 0.3 * s, 240));
    v.push_back(tube(L.at(0.8, 0.8, 0.5), {0, 0, 1}, 0.08 * s, 0.35 * s, 215));
    v.push_back(tube(L.at(0.3, 0.3, 0.6), {1, 1, 1}, 0.05 * s, 0.25 * s, 190));
    // Rods: a line of single voxels along y, and an oblique one about a voxel across.
    v.push_back(makeCylinder({L.snap(0.75, L.w), L.h / 2, L.snap(0.3, L.d)}, 0.5, 0.4 * s,
                             axisRot({0, 1, 0}), 165));
    v.push_back(makeCylinder(L.at(0.5, 0.6, 0.3), 0.71, 0.4 * s, axisRot({1, 0.4, 0.25}), 140));

    VolumeInfo info;
    info.dims = dims;
    info.sourceType = VoxelType::UInt8;
    info.kind = VolumeKind::Scalar;
    info.storedBits = 8;
    info.name = "sheets";
    return std::make_unique<ScenePhantom>("sheets", std::move(info), seed, std::move(v));
}

} // namespace svr::phantoms
