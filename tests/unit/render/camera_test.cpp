// Camera construction, validation of degenerate cameras, pixel rays.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/camera.h"

namespace svr {
namespace {

TEST(Camera, CentrePixelLooksAtTheFocalPoint) {
    CameraParams p;
    p.position = Vec3(0.f, 0.f, 10.f);
    p.focalPoint = Vec3(0.f);
    Camera c = Camera::make(p, 5, 3);
    Vec3 o, d;
    c.ray(2, 1, o, d);
    EXPECT_FLOAT_EQ(d.z, -1.f);
    EXPECT_EQ(d.x, 0.f);
    EXPECT_EQ(d.y, 0.f);
    // Top row looks up, left column looks left; the vertical field of view is viewAngle.
    c.ray(2, 0, o, d);
    EXPECT_GT(d.y, 0.f);
    c.ray(0, 1, o, d);
    EXPECT_LT(d.x, 0.f);
    Camera one = Camera::make(p, 1, 1);
    EXPECT_NEAR(length(one.up), std::tan(15.0 * M_PI / 180.0), 1e-6);
}

TEST(Camera, OrthographicRaysAreParallel) {
    CameraParams p;
    p.position = Vec3(0.f, 0.f, 10.f);
    p.parallelProjection = true;
    p.parallelScale = 2.f;
    Camera c = Camera::make(p, 4, 4);
    Vec3 o, d;
    c.ray(0, 0, o, d);
    EXPECT_FLOAT_EQ(d.z, -1.f);
    EXPECT_FLOAT_EQ(o.x, -1.5f);
    EXPECT_FLOAT_EQ(o.y, 1.5f);
    EXPECT_FLOAT_EQ(c.pixelsPerMm(123.f), 1.f);
}

TEST(Camera, DegenerateCamerasAreRejected) {
    CameraParams ok;
    EXPECT_NO_THROW(validate(ok, "v"));
    CameraParams p = ok;
    p.viewUp = Vec3(0.f);
    EXPECT_THROW(validate(p, "v"), Error);
    p = ok;
    p.viewUp = Vec3(0.f, 0.f, 3.f); // parallel to the view direction
    EXPECT_THROW(validate(p, "v"), Error);
    p = ok;
    p.focalPoint = p.position;
    EXPECT_THROW(validate(p, "v"), Error);
    for (float angle : {0.f, 180.f, -5.f, 200.f}) {
        p = ok;
        p.viewAngle = angle;
        EXPECT_THROW(validate(p, "v"), Error);
    }
    p = ok;
    p.position.x = NAN;
    EXPECT_THROW(validate(p, "v"), Error);
    p = ok;
    p.parallelProjection = true;
    p.parallelScale = 0.f;
    EXPECT_THROW(validate(p, "v"), Error);
}

} // namespace
} // namespace svr
