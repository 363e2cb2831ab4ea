// The phantoms made of solids on a zero background (labels, sheets, shells): solids are painted
// in order, a later one over an earlier one, and the truth at a point is the last solid that
// holds it. Also the per-kind factories that phantom.cpp dispatches to.
#pragma once

#include <vector>

#include "phantoms/phantom.h"
#include "phantoms/solids.h"

namespace svr::phantoms {

class ScenePhantom : public Phantom {
public:
    ScenePhantom(std::string kindName, VolumeInfo info, std::uint64_t seed,
                 std::vector<Solid> solids);

    void renderSlice(std::int64_t z, std::uint16_t* out) const override;
    float truthAt(Vec3 p) const override;

    const std::vector<Solid>& solids() const { return mSolids; }

private:
    std::vector<Solid> mSolids;
};

// Maps the scene's normalised layout to a grid: anchors are fractions of each axis, sizes are
// fractions of the smallest axis, so every grid shows the same scene with true shapes.
struct Layout {
    explicit Layout(std::array<std::int64_t, 3> dims);
    D3 at(double fx, double fy, double fz) const { return {fx * w, fy * h, fz * d}; }
    // An anchor plus an offset in size units (keeps touching solids touching at any size).
    D3 at(double fx, double fy, double fz, D3 offset) const { return at(fx, fy, fz) + offset * s; }
    // The centre of the voxel nearest a fraction, so an axis-aligned one-voxel sheet hits
    // exactly one layer of voxel centres.
    double snap(double f, double extent) const;
    double w, h, d, s;
};

PhantomPtr makeCtPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed);
PhantomPtr makeLabelPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed);
PhantomPtr makeSheetPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed);
PhantomPtr makeShellPhantom(std::array<std::int64_t, 3> dims, std::uint64_t seed);

} // namespace svr::phantoms
