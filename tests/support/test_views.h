// Test fixture: views built from a camera alone, on a transparent background, for tests that
// fire rays at known boxes (render, stability).
#pragma once

#include "render/renderer.h"

namespace svr::test {

inline View orthographicView(Vec3 position, Vec3 focal, Vec3 up, float scale, int w, int h) {
    View v;
    v.camera.position = position;
    v.camera.focalPoint = focal;
    v.camera.viewUp = up;
    v.camera.parallelProjection = true;
    v.camera.parallelScale = scale;
    v.width = w;
    v.height = h;
    v.background = Rgba{0, 0, 0, 0};
    return v;
}

inline View perspectiveView(Vec3 position, Vec3 focal, Vec3 up, float angle, int w, int h) {
    View v;
    v.camera.position = position;
    v.camera.focalPoint = focal;
    v.camera.viewUp = up;
    v.camera.viewAngle = angle;
    v.width = w;
    v.height = h;
    v.background = Rgba{0, 0, 0, 0};
    return v;
}

} // namespace svr::test
