// Exact geometry of the unit cube [-1/2, 1/2]^3 cut by a plane dot(n, p) = d: the volume and
// first moments on each side (for splitParts) and the cross-section area through the centre
// (the slope of a cube's partial-volume profile, used by the fit's offset refinement).
#pragma once

#include "core/vec.h"

namespace svr {

struct CubeCut {
    double frontVolume = 1.0; // volume with dot(n, p) > d
    Vec3 frontCentroid;       // centroids relative to the cube centre
    Vec3 backCentroid;
};

// n need not be normalised (it is scaled along with d); a zero n leaves the whole cube in front.
CubeCut cutUnitCube(Vec3 n, float d);

// Area of the cube's cross-section by the plane through its centre with unit normal n
// (1 for an axis, sqrt(2) for a face diagonal, 3 sqrt(3) / 4 for the body diagonal).
float centralSectionArea(Vec3 n);

} // namespace svr
