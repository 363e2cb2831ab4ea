#include "render/patient_view.h"

#include <cctype>
#include <cmath>

#include "core/error.h"
#include "core/patient_frame.h"
#include "render/renderer.h"

namespace svr {

namespace {

struct Names {
    PatientView view;
    const char* name;
    const char* letter;
};
constexpr Names kNames[] = {
    {PatientView::Anterior, "anterior", "A"}, {PatientView::Posterior, "posterior", "P"},
    {PatientView::Left, "left", "L"},         {PatientView::Right, "right", "R"},
    {PatientView::Superior, "superior", "S"}, {PatientView::Inferior, "inferior", "I"},
};

// A basis: finite, and not (nearly) singular.
bool usable(const Matrix3& d) {
    for (const auto& row : d)
        for (double v : row)
            if (!std::isfinite(v)) return false;
    return std::fabs(determinant(d)) > 1e-9;
}

Vec3 toVec3(const Vector3d& v) { return Vec3(float(v[0]), float(v[1]), float(v[2])); }

} // namespace

PatientView parsePatientView(const std::string& name) {
    std::string lower;
    for (char c : name) lower += char(std::tolower(static_cast<unsigned char>(c)));
    for (const Names& n : kNames)
        if (lower == n.name || name == n.letter) return n.view;
    throw Error("unknown view preset '" + name +
                "' (known: anterior, posterior, left, right, superior, inferior)");
}

const char* toString(PatientView view) {
    for (const Names& n : kNames)
        if (n.view == view) return n.name;
    return "anterior";
}

Vec3 patientToVolume(const VolumeInfo& volume, Vec3 lps) {
    Vector3d v;
    if (!patientToVolumeAxes(volume.directions, {lps.x, lps.y, lps.z}, v, 1e-9)) return normalize(lps);
    return normalize(toVec3(v));
}

std::string orientationCode(const VolumeInfo& volume) {
    const Matrix3& d = usable(volume.directions)
                           ? volume.directions
                           : Matrix3{{{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
    const char positive[3] = {'L', 'P', 'S'}, negative[3] = {'R', 'A', 'I'};
    std::string code;
    for (const auto& row : d) {
        int axis = 0;
        for (int a = 1; a < 3; ++a)
            if (std::fabs(row[std::size_t(a)]) > std::fabs(row[std::size_t(axis)])) axis = a;
        code += row[std::size_t(axis)] >= 0.0 ? positive[axis] : negative[axis];
    }
    return code;
}

bool isMirrored(const VolumeInfo& volume) {
    return usable(volume.directions) && determinant(volume.directions) < 0.0;
}

View patientView(const VolumeInfo& volume, PatientView view, float distanceScale) {
    View v = orbitView(volume, 0.f, 0.f, distanceScale); // distance, scale and preset
    const char* letter = "A";
    for (const Names& n : kNames)
        if (n.view == view) letter = n.letter;
    const PatientSide& side = *patientSide(letter[0]);
    const Vec3 centre = v.camera.focalPoint;
    const float distance = length(v.camera.position - centre);
    v.camera.position = centre + patientToVolume(volume, toVec3(side.eye)) * distance;
    v.camera.viewUp = patientToVolume(volume, toVec3(side.up));
    return v;
}

} // namespace svr
