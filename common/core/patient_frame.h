// The patient's frame for views named by anatomy, shared by the renderer (render/patient_view.h)
// and the native client (client/viewer/camera_math.h), and the vector algebra of scanner-frame
// directions the readers use too. A dataset's `directions` hold, in row i,
// the scanner-frame (LPS) direction of volume axis i; the sides are Slicer's: A looks at the
// face with superior up, S down on the head with anterior up.
#pragma once

#include <array>
#include <cmath>

namespace svr {

using Matrix3 = std::array<std::array<double, 3>, 3>;
using Vector3d = std::array<double, 3>;

inline double length(const Vector3d& v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

inline Vector3d cross(const Vector3d& a, const Vector3d& b) {
    return {{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]}};
}

inline double determinant(const Matrix3& d) {
    return d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
           d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
           d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
}

// The volume-frame components v of patient direction `lps` (w = sum_i v_i d_i, so v solves
// D^T v = w, by Cramer's rule), not normalised; false when the determinant is not finite or
// smaller than `minDeterminant` in magnitude (not a basis).
inline bool patientToVolumeAxes(const Matrix3& d, const Vector3d& lps, Vector3d& v,
                                double minDeterminant) {
    const double det = determinant(d);
    if (!std::isfinite(det) || !(std::fabs(det) >= minDeterminant)) return false;
    for (std::size_t i = 0; i < 3; ++i) {
        Matrix3 m = d;
        m[i] = lps;
        v[i] = determinant(m) / det;
    }
    return true;
}

struct PatientSide {
    char letter;    // A P L R S I
    Vector3d eye;   // where the eye sits, from the centre (LPS)
    Vector3d up;    // which way is up on the screen (LPS)
};

inline constexpr PatientSide kPatientSides[] = {
    {'A', {0, -1, 0}, {0, 0, 1}}, {'P', {0, 1, 0}, {0, 0, 1}},  {'L', {1, 0, 0}, {0, 0, 1}},
    {'R', {-1, 0, 0}, {0, 0, 1}}, {'S', {0, 0, 1}, {0, -1, 0}}, {'I', {0, 0, -1}, {0, -1, 0}},
};

// The side of `letter`, or null for any other character.
inline const PatientSide* patientSide(char letter) {
    for (const PatientSide& s : kPatientSides)
        if (s.letter == letter) return &s;
    return nullptr;
}

} // namespace svr
