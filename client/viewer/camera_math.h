// The camera the user moves (VTK convention, millimetres in the volume frame) and the moves the
// browser viewer gives them (web/js/camera.js, the same formulas): orbit about the focal point
// (a drag across the viewport's height turns 180°, the up vector turns with the camera), pan
// (the point under the cursor stays under it), dolly, and the anatomical views from the
// dataset's LPS `directions`. Deltas are in window points, y down.
#pragma once

#include <array>
#include <string>

#include <nlohmann/json.hpp>

namespace svr::client {

using Vec3d = std::array<double, 3>;

struct ViewCamera {
    Vec3d position{0, 0, 1};
    Vec3d focalPoint{0, 0, 0};
    Vec3d viewUp{0, 1, 0};
    double viewAngle = 30;
    bool parallelProjection = false;
    double parallelScale = 1;
};

// The fields of a view JSON "camera" object over `base` (absent fields keep base's); throws
// svr::Error naming `what` for wrong types or non-finite numbers (the server checks the rest).
ViewCamera cameraFromJson(const nlohmann::json& j, const ViewCamera& base, const std::string& what);
nlohmann::json cameraToJson(const ViewCamera& c);

ViewCamera orbit(const ViewCamera& c, double dx, double dy, double viewportHeight);
ViewCamera pan(const ViewCamera& c, double dx, double dy, double viewportHeight);
// factor > 1 comes closer; never nearer than minDistance; orthographic views scale instead.
ViewCamera dolly(const ViewCamera& c, double factor, double minDistance);
// The wheel's dolly factor for `pixels` scrolled (positive: towards the user, as a browser's
// deltaY), as the viewer's exp(-pixels * 0.002).
double wheelFactor(double pixels);

// True when the scanner frame is left-handed (det(directions) < 0, as many NIfTI files are): the
// server's picture of the volume frame is then the patient's mirror image, so the window shows it
// flipped left-right and the controls flip their horizontal motion (as the browser viewer does).
bool isMirrored(const nlohmann::json& directions);

// A patient direction (LPS) in the volume frame: row i of `directions` is the LPS direction of
// volume axis i, so v = (Dᵀ)⁻¹ w; a missing or singular matrix is the identity.
Vec3d patientToVolume(const nlohmann::json& directions, const Vec3d& lps);
// The camera of anatomical view `key` (one of "APLRSI") for a dataset description (`extent`,
// `directions`): looking at the centre from that side, keeping the distance and projection.
// A: from the patient's front, up superior; S: from above, up anterior (as in Slicer).
ViewCamera anatomicalView(const ViewCamera& c, char key, const nlohmann::json& description);

} // namespace svr::client
