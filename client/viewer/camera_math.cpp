#include "client/viewer/camera_math.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "core/patient_frame.h"

namespace svr::client {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3d add(const Vec3d& a, const Vec3d& b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3d sub(const Vec3d& a, const Vec3d& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3d scale(const Vec3d& a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
double dot(const Vec3d& a, const Vec3d& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
Vec3d cross(const Vec3d& a, const Vec3d& b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double length(const Vec3d& a) {
    return std::sqrt(dot(a, a));
}
Vec3d normalize(const Vec3d& a) {
    const double n = length(a);
    return n > 0 ? scale(a, 1 / n) : Vec3d{0, 0, 0};
}

// v rotated by `angle` radians about the unit `axis` (Rodrigues).
Vec3d rotate(const Vec3d& v, const Vec3d& axis, double angle) {
    const double c = std::cos(angle), s = std::sin(angle);
    return add(add(scale(v, c), scale(cross(axis, v), s)), scale(axis, dot(axis, v) * (1 - c)));
}

struct Basis {
    Vec3d dir, up, right;
};

// Unit direction of projection, up (orthogonalised) and right = dir × up.
Basis basis(const ViewCamera& c) {
    Basis b;
    b.dir = normalize(sub(c.focalPoint, c.position));
    b.right = normalize(cross(b.dir, c.viewUp));
    b.up = cross(b.right, b.dir);
    return b;
}

double number(const nlohmann::json& j, const std::string& what, const char* key) {
    if (!j.is_number() || !std::isfinite(j.get<double>()))
        throw Error(what + ": camera " + key + " must be a finite number");
    return j.get<double>();
}

Vec3d vec3(const nlohmann::json& j, const std::string& what, const char* key) {
    if (!j.is_array() || j.size() != 3)
        throw Error(what + ": camera " + key + " must be an array of 3 numbers");
    return {number(j[0], what, key), number(j[1], what, key), number(j[2], what, key)};
}

} // namespace

ViewCamera cameraFromJson(const nlohmann::json& j, const ViewCamera& base,
                          const std::string& what) {
    if (!j.is_object()) throw Error(what + ": camera must be an object");
    ViewCamera c = base;
    if (j.contains("position")) c.position = vec3(j["position"], what, "position");
    if (j.contains("focalPoint")) c.focalPoint = vec3(j["focalPoint"], what, "focalPoint");
    if (j.contains("viewUp")) c.viewUp = vec3(j["viewUp"], what, "viewUp");
    if (j.contains("viewAngle")) c.viewAngle = number(j["viewAngle"], what, "viewAngle");
    if (j.contains("parallelScale"))
        c.parallelScale = number(j["parallelScale"], what, "parallelScale");
    if (j.contains("parallelProjection")) {
        if (!j["parallelProjection"].is_boolean())
            throw Error(what + ": camera parallelProjection must be true or false");
        c.parallelProjection = j["parallelProjection"].get<bool>();
    }
    return c;
}

nlohmann::json cameraToJson(const ViewCamera& c) {
    return {{"position", c.position},
            {"focalPoint", c.focalPoint},
            {"viewUp", c.viewUp},
            {"viewAngle", c.viewAngle},
            {"parallelProjection", c.parallelProjection},
            {"parallelScale", c.parallelScale}};
}

ViewCamera orbit(const ViewCamera& c, double dx, double dy, double viewportHeight) {
    const double radiansPerPixel = kPi / std::max(1.0, viewportHeight);
    const Basis b = basis(c);
    // Azimuth about up: the scene follows the drag to the right.
    Vec3d offset = rotate(sub(c.position, c.focalPoint), b.up, -dx * radiansPerPixel);
    // Elevation about the new right: dragging down lifts the camera; up turns along, so the
    // view never flips at the poles.
    const Vec3d rightAfter = normalize(cross(normalize(scale(offset, -1)), b.up));
    offset = rotate(offset, rightAfter, -dy * radiansPerPixel);
    ViewCamera next = c;
    next.position = add(c.focalPoint, offset);
    next.viewUp = normalize(rotate(b.up, rightAfter, -dy * radiansPerPixel));
    return next;
}

ViewCamera pan(const ViewCamera& c, double dx, double dy, double viewportHeight) {
    const Basis b = basis(c);
    // Millimetres per pixel at the focal point.
    const double height = c.parallelProjection ? 2 * c.parallelScale
                                               : 2 * length(sub(c.position, c.focalPoint)) *
                                                     std::tan(c.viewAngle * kPi / 360);
    const double k = height / std::max(1.0, viewportHeight);
    const Vec3d shift = add(scale(b.right, -dx * k), scale(b.up, dy * k));
    ViewCamera next = c;
    next.position = add(c.position, shift);
    next.focalPoint = add(c.focalPoint, shift);
    return next;
}

ViewCamera dolly(const ViewCamera& c, double factor, double minDistance) {
    ViewCamera next = c;
    if (!(factor > 0) || !std::isfinite(factor)) return next;
    if (c.parallelProjection) {
        next.parallelScale = std::max(1e-3, c.parallelScale / factor);
        return next;
    }
    const Vec3d offset = sub(c.position, c.focalPoint);
    const double distance = std::max(minDistance, length(offset) / factor);
    next.position = add(c.focalPoint, scale(normalize(offset), distance));
    return next;
}

double wheelFactor(double pixels) {
    return std::exp(-pixels * 0.002);
}

// The 3×3 `directions` rows into d; false (d untouched past the first bad entry) when malformed.
static bool readDirections(const nlohmann::json& directions, Matrix3& d) {
    bool ok = directions.is_array() && directions.size() == 3;
    for (std::size_t i = 0; ok && i < 3; ++i) {
        ok = directions[i].is_array() && directions[i].size() == 3;
        for (std::size_t k = 0; ok && k < 3; ++k) {
            ok = directions[i][k].is_number() && std::isfinite(directions[i][k].get<double>());
            if (ok) d[i][k] = directions[i][k].get<double>();
        }
    }
    return ok;
}

bool isMirrored(const nlohmann::json& directions) {
    Matrix3 d{};
    return readDirections(directions, d) && determinant(d) < 0;
}

Vec3d patientToVolume(const nlohmann::json& directions, const Vec3d& lps) {
    Matrix3 d{};
    Vector3d v;
    if (!readDirections(directions, d) || !patientToVolumeAxes(d, lps, v, 1e-12))
        return normalize(lps);
    return normalize(v);
}

ViewCamera anatomicalView(const ViewCamera& c, char key, const nlohmann::json& description) {
    const PatientSide* side = patientSide(key);
    if (!side) return c;
    Vec3d extent{1, 1, 1};
    if (description.contains("extent"))
        extent = vec3(description["extent"], "description", "extent");
    const nlohmann::json directions = description.value("directions", nlohmann::json());
    const Vec3d centre = scale(extent, 0.5);
    double distance = length(sub(c.position, c.focalPoint));
    if (!(distance > 0)) distance = length(extent) * 2;
    ViewCamera next = c;
    next.focalPoint = centre;
    next.position = add(centre, scale(patientToVolume(directions, side->eye), distance));
    next.viewUp = patientToVolume(directions, side->up);
    return next;
}

} // namespace svr::client
