#include "render/camera.h"

#include <cmath>
#include <string>

#include "core/error.h"

namespace svr {

namespace {
bool finite(Vec3 v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }
} // namespace

void validate(const CameraParams& c, const char* what) {
    if (!finite(c.position) || !finite(c.focalPoint) || !finite(c.viewUp) ||
        !std::isfinite(c.viewAngle) || !std::isfinite(c.parallelScale))
        throw fileError(what, "camera values must be finite numbers");
    Vec3 dir = c.focalPoint - c.position;
    float dl = length(dir);
    if (!(dl > 0.f) || !std::isfinite(dl))
        throw fileError(what, "camera position and focal point must differ");
    float ul = length(c.viewUp);
    if (!(ul > 0.f) || !std::isfinite(ul)) throw fileError(what, "camera viewUp must not be zero");
    float sine = length(cross(dir / dl, c.viewUp / ul));
    if (!(sine > 1e-4f)) throw fileError(what, "camera viewUp is parallel to the view direction");
    if (!(c.viewAngle > 0.f && c.viewAngle < 180.f))
        throw fileError(what, "camera viewAngle must be in (0, 180) degrees");
    if (c.parallelProjection && !(c.parallelScale > 0.f))
        throw fileError(what, "camera parallelScale must be positive");
}

Camera Camera::make(const CameraParams& p, int width, int height) {
    Camera c;
    c.width = width;
    c.height = height;
    c.parallel = p.parallelProjection;
    c.eye = p.position;
    c.forward = normalize(p.focalPoint - p.position);
    Vec3 right = normalize(cross(c.forward, p.viewUp));
    Vec3 up = cross(right, c.forward);
    float aspect = float(width) / float(height);
    float halfHeight = c.parallel ? p.parallelScale
                                  : float(std::tan(double(p.viewAngle) * M_PI / 360.0));
    c.right = right * (halfHeight * aspect);
    c.up = up * halfHeight;
    return c;
}

bool Camera::project(Vec3 world, float& x, float& y) const {
    const Vec3 rel = world - eye;
    float depth = 1.f;
    if (!parallel) {
        depth = dot(rel, forward);
        if (!(depth > 1e-3f)) return false;
    }
    const float u = dot(rel, right) / (dot(right, right) * depth);
    const float v = dot(rel, up) / (dot(up, up) * depth);
    x = (u + 1.f) * 0.5f * float(width) - 0.5f;
    y = (1.f - v) * 0.5f * float(height) - 0.5f;
    return std::isfinite(x) && std::isfinite(y);
}

float Camera::pixelsPerMm(float distance) const {
    float halfHeight = length(up);
    if (parallel) return float(height) / (2.f * halfHeight);
    if (!(distance > 0.f)) return kInfinity;
    return float(height) / (2.f * halfHeight * distance);
}

} // namespace svr
