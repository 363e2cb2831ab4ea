// The "shells" phantom: nested spherical shells with distinct values around a central ball, on a
// zero background, hard-edged. A spike transfer function on one value must show that shell
// alone; interpolating methods invent the values in between and light up the others.
#include <algorithm>

#include "phantoms/scene_phantom.h"

namespace svr::phantoms {

PhantomPtr makeShellPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed) {
    Layout L(dims);
    const D3 centre = L.at(0.5, 0.5, 0.5);
    const double radius = L.s / 2, thickness = 0.05 * radius;
    std::vector<Solid> v;
    for (int k = 0; k < 6; ++k) {
        double outer = radius * (0.92 - 0.15 * k);
        double hollow = std::max(0.0, 1.0 - thickness / outer);
        v.push_back(makeEllipsoid(centre, {outer, outer, outer}, identityRot(),
                                  std::uint16_t(40 * (k + 1)), hollow));
    }
    v.push_back(makeSphere(centre, 0.1 * radius, 255));

    VolumeInfo info;
    info.dims = dims;
    info.sourceType = VoxelType::UInt8;
    info.kind = VolumeKind::Scalar;
    info.storedBits = 8;
    info.name = "shells";
    return std::make_unique<ScenePhantom>("shells", std::move(info), seed, std::move(v));
}

} // namespace svr::phantoms
