// The camera in the VTK convention (position, focal point, view-up, vertical view angle,
// parallel projection with a parallel scale) and its host-device form that makes pixel rays.
//
// Pixel (x, y) has y = 0 at the TOP row; its ray goes through the pixel centre. Perspective
// rays start at the eye; orthographic rays start on the plane through the eye normal to the
// view direction. Both have unit world directions, so the ray parameter is millimetres.
#pragma once

#include "core/hostdev.h"
#include "core/vec.h"
#include "render/geometry.h"

namespace svr {

struct CameraParams {
    Vec3 position{0.f, 0.f, 1.f};
    Vec3 focalPoint{0.f, 0.f, 0.f};
    Vec3 viewUp{0.f, 1.f, 0.f};
    float viewAngle = 30.f;        // vertical field of view, degrees, in (0, 180)
    bool parallelProjection = false;
    float parallelScale = 1.f;     // half the viewport height in mm (orthographic)
};

// Throws svr::Error (naming `what`) for non-finite values, a zero view direction, a zero view-up
// or one parallel to the view direction, a view angle outside (0, 180), parallelScale <= 0.
void validate(const CameraParams& camera, const char* what);

struct Camera {
    Vec3 eye, forward, right, up; // right/up scaled to half the viewport at unit distance
    int width = 1, height = 1;
    bool parallel = false;

    // Host side: params must be valid (validate()).
    static Camera make(const CameraParams& params, int width, int height);

    SVR_HOSTDEV void ray(int x, int y, Vec3& origin, Vec3& dir) const {
        float u = (float(x) + 0.5f) / float(width) * 2.f - 1.f;
        float v = 1.f - (float(y) + 0.5f) / float(height) * 2.f;
        if (parallel) {
            origin = eye + right * u + up * v;
            dir = forward;
        } else {
            origin = eye;
            dir = normalize(forward + right * u + up * v);
        }
    }

    // The inverse of ray(): the continuous pixel position (x right, y down; pixel centres at
    // integers) that `world` projects to. False when it is not in front of a perspective eye.
    bool project(Vec3 world, float& x, float& y) const;

    // Pixels per millimetre at distance `distance` from the eye (the LOD test).
    float pixelsPerMm(float distance) const;
};

} // namespace svr
