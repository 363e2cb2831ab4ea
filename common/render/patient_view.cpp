#include "render/patient_view.h"

#include <cctype>
#include <cmath>

#include "core/error.h"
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

// Where the eye sits and which way is up, as patient directions (LPS).
struct Placement {
    Vec3 eye, up;
};

Placement placement(PatientView view) {
    const Vec3 A(0, -1, 0), P(0, 1, 0), L(1, 0, 0), R(-1, 0, 0), S(0, 0, 1), I(0, 0, -1);
    switch (view) {
    case PatientView::Anterior: return {A, S};
    case PatientView::Posterior: return {P, S};
    case PatientView::Left: return {L, S};
    case PatientView::Right: return {R, S};
    case PatientView::Superior: return {S, A};
    case PatientView::Inferior: return {I, A};
    }
    return {A, S};
}

double determinant(const std::array<std::array<double, 3>, 3>& d) {
    return d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
           d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
           d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
}

bool usable(const std::array<std::array<double, 3>, 3>& d) {
    for (const auto& row : d)
        for (double v : row)
            if (!std::isfinite(v)) return false;
    return std::fabs(determinant(d)) > 1e-9;
}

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
    const auto& d = volume.directions;
    if (!usable(d)) return normalize(lps);
    // Row i of d is the LPS direction of volume axis i: w = sum_i v_i d_i, so v solves
    // D^T v = w, by Cramer's rule on the columns of D^T (the rows of d).
    const double w[3] = {lps.x, lps.y, lps.z};
    const double det = determinant(d);
    double v[3];
    for (int i = 0; i < 3; ++i) {
        std::array<std::array<double, 3>, 3> m = d;
        m[std::size_t(i)] = {w[0], w[1], w[2]};
        v[i] = determinant(m) / det;
    }
    return normalize(Vec3(float(v[0]), float(v[1]), float(v[2])));
}

std::string orientationCode(const VolumeInfo& volume) {
    const auto& d = usable(volume.directions) ? volume.directions
                                              : std::array<std::array<double, 3>, 3>{
                                                    {{{1, 0, 0}}, {{0, 1, 0}}, {{0, 0, 1}}}};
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
    const Placement p = placement(view);
    const Vec3 centre = v.camera.focalPoint;
    const float distance = length(v.camera.position - centre);
    v.camera.position = centre + patientToVolume(volume, p.eye) * distance;
    v.camera.viewUp = patientToVolume(volume, p.up);
    return v;
}

} // namespace svr
