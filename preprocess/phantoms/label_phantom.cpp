// The "labels" phantom (the source's statues): voxelised solids on a plinth, some touching, some
// thin, each its own label. The layout is normalised (see Layout) so 64^3 and 1911x1908x1813
// show the same scene; the seed does not change it (there is no noise in a label volume).
#include <cmath>

#include "phantoms/scene_phantom.h"

namespace svr::phantoms {

namespace {

struct Named {
    const char* name;
    std::array<std::uint8_t, 4> rgba;
    Solid solid;
};

std::vector<Named> statues(const Layout& L) {
    const double plinthTop = 0.05; // above the plinth anchor, in size units
    auto rz = [](double deg) { return eulerRot(0, 0, deg); };
    const Rot id = identityRot();
    const double s = L.s;
    std::vector<Named> v;
    auto add = [&](const char* name, std::array<std::uint8_t, 4> rgba, Solid solid) {
        v.push_back({name, rgba, solid});
    };
    // value is filled in below from the position in the list.
    add("plinth", {150, 140, 130, 255},
        makeBox(L.at(0.5, 0.5, 0.1), D3{0.42, 0.42, 0.05} * s, id, 0));
    add("ball", {220, 60, 50, 255},
        makeSphere(L.at(0.27, 0.27, 0.1, {0, 0, plinthTop + 0.12}), 0.12 * s, 0));
    add("column", {235, 225, 200, 255},
        makeCylinder(L.at(0.73, 0.27, 0.1, {0, 0, plinthTop + 0.2}), 0.06 * s, 0.2 * s, id, 0));
    add("spire", {90, 160, 220, 255},
        makeCone(L.at(0.73, 0.27, 0.1, {0, 0, plinthTop + 0.4 + 0.08}), 0.09 * s, 0.08 * s, id, 0));
    add("collar", {240, 190, 40, 255},
        makeTorus(L.at(0.73, 0.27, 0.1, {0, 0, plinthTop + 0.12}), 0.08 * s, 0.02 * s, id, 0));
    add("ring", {60, 180, 90, 255},
        makeTorus(L.at(0.27, 0.73, 0.1, {0, 0, plinthTop + 0.11 + 0.035}), 0.11 * s, 0.035 * s,
                  axisRot({0, 1, 0}), 0));
    add("block", {120, 90, 200, 255},
        makeBox(L.at(0.73, 0.73, 0.1, {0, 0, plinthTop + 0.1}), D3{0.1, 0.07, 0.1} * s, rz(30), 0));
    add("egg", {250, 240, 220, 255},
        makeEllipsoid(L.at(0.73, 0.73, 0.1, {0, 0, plinthTop + 0.2 + 0.09}),
                      D3{0.06, 0.06, 0.09} * s, id, 0));
    add("disc", {200, 100, 160, 255},
        makeEllipsoid(L.at(0.5, 0.5, 0.5), D3{0.14, 0.14, 0.025} * s, eulerRot(30, 15, 0), 0));
    add("axle", {40, 40, 40, 255},
        makeCylinder(L.at(0.5, 0.5, 0.5), 0.008 * s, 0.3 * s, axisRot({1, 0.5, 0.8}), 0));
    add("plate", {180, 200, 210, 255},
        makeBox(L.at(0.5, 0.5, 0.88), D3{0.3, 0.22, 0.006} * s, eulerRot(0, 8, 0), 0));
    add("hoop", {250, 130, 30, 255},
        makeTorus(L.at(0.5, 0.5, 0.5), 0.2 * s, 0.01 * s,
                  axisRot({0, std::sin(M_PI / 3), std::cos(M_PI / 3)}), 0));
    add("bead 1", {230, 30, 30, 255}, makeSphere(L.at(0.5, 0.2, 0.62, {-0.1, 0, 0}), 0.05 * s, 0));
    add("bead 2", {30, 230, 30, 255}, makeSphere(L.at(0.5, 0.2, 0.62), 0.05 * s, 0));
    add("bead 3", {30, 30, 230, 255}, makeSphere(L.at(0.5, 0.2, 0.62, {0.1, 0, 0}), 0.05 * s, 0));
    add("nut", {160, 120, 70, 255},
        makeEllipsoid(L.at(0.22, 0.55, 0.6), D3{0.09, 0.09, 0.09} * s, id, 0, 0.65));
    add("kernel", {250, 220, 120, 255}, makeSphere(L.at(0.22, 0.55, 0.6), 0.045 * s, 0));
    add("top", {100, 220, 220, 255},
        makeCone(L.at(0.8, 0.55, 0.6), 0.07 * s, 0.08 * s, eulerRot(180, 0, 0), 0));
    add("log", {140, 90, 50, 255},
        makeCylinder(L.at(0.5, 0.14, 0.1, {0, 0, plinthTop + 0.05}), 0.05 * s, 0.22 * s,
                     axisRot({1, 0, 0}), 0));
    add("cube", {210, 210, 60, 255},
        makeBox(L.at(0.5, 0.14, 0.1, {0, 0, plinthTop + 0.1 + 0.04}), D3{0.04, 0.04, 0.04} * s, id,
                0));
    add("wall", {170, 170, 250, 255},
        makeBox(L.at(0.55, 0.86, 0.1, {0, 0, plinthTop + 0.12}), D3{0.18, 0.004, 0.12} * s, rz(35),
                0));
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i].solid.value = std::uint16_t(i + 1);
    return v;
}

} // namespace

PhantomPtr makeLabelPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed) {
    VolumeInfo info;
    info.dims = dims;
    info.sourceType = VoxelType::UInt8;
    info.kind = VolumeKind::Label;
    info.storedBits = 8;
    info.name = "statues";
    std::vector<Solid> solids;
    for (const Named& n : statues(Layout(dims))) {
        info.labels.push_back({n.solid.value, n.name, n.rgba});
        solids.push_back(n.solid);
    }
    return std::make_unique<ScenePhantom>("labels", std::move(info), seed, std::move(solids));
}

} // namespace svr::phantoms
