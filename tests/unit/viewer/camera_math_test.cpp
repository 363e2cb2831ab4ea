// The camera moves against the browser viewer's web/js/camera.js: the expected numbers were
// printed by that module for the same inputs, so a drag moves the view alike in both clients.
#include <gtest/gtest.h>

#include <cmath>

#include "client/viewer/camera_math.h"

namespace svr::client {
namespace {

ViewCamera sample() {
    ViewCamera c;
    c.position = {10, -40, 25};
    c.focalPoint = {12, 8, 20};
    c.viewUp = {0.1, 0, 1};
    c.viewAngle = 30;
    c.parallelScale = 50;
    return c;
}

void expectNear(const Vec3d& got, const Vec3d& want, double tolerance = 1e-6) {
    for (int i = 0; i < 3; ++i)
        EXPECT_NEAR(got[std::size_t(i)], want[std::size_t(i)], tolerance) << "component " << i;
}

TEST(CameraMath, OrbitMatchesTheBrowserViewer) {
    const ViewCamera c = orbit(sample(), 37, -21, 480);
    expectNear(c.position, {-2.013658492, -38.219652664, 19.399097907});
    expectNear(c.focalPoint, {12, 8, 20});
    expectNear(c.viewUp, {0.064969579, -0.032665167, 0.997352466});
}

TEST(CameraMath, ADragAcrossTheViewportHeightTurnsHalfWay) {
    ViewCamera c;
    c.position = {0, -10, 0};
    c.focalPoint = {0, 0, 0};
    c.viewUp = {0, 0, 1};
    expectNear(orbit(c, 480, 0, 480).position, {0, 10, 0});
    // Dragging down half the height lifts the camera over the top; up turns along (no flip).
    const ViewCamera above = orbit(c, 0, 240, 480);
    expectNear(above.position, {0, 0, 10});
    expectNear(above.viewUp, {0, 1, 0});
}

TEST(CameraMath, PanKeepsThePointUnderTheCursor) {
    const ViewCamera c = pan(sample(), 15, 9, 480);
    expectNear(c.position, {9.24672977, -39.910208365, 25.560691603});
    expectNear(c.focalPoint, {11.24672977, 8.089791635, 20.560691603});
    // The shift is the drag times the millimetres per pixel at the focal point.
    const double distance = std::sqrt(4 + 48 * 48 + 25);
    const double mmPerPixel = 2 * distance * std::tan(15 * M_PI / 180) / 480;
    const Vec3d shift{c.focalPoint[0] - 12, c.focalPoint[1] - 8, c.focalPoint[2] - 20};
    EXPECT_NEAR(std::sqrt(shift[0] * shift[0] + shift[1] * shift[1] + shift[2] * shift[2]),
                mmPerPixel * std::sqrt(15 * 15 + 9 * 9), 1e-9);
}

TEST(CameraMath, WheelDollyMatchesTheBrowserViewer) {
    EXPECT_DOUBLE_EQ(wheelFactor(120), std::exp(-120 * 0.002));
    const ViewCamera c = dolly(sample(), wheelFactor(120), 1);
    expectNear(c.position, {9.457501699, -53.019959215, 26.356245752});
    // Never closer than the minimum distance, and orthographic views scale instead.
    const ViewCamera near = dolly(sample(), 1e6, 2);
    const Vec3d d{near.position[0] - 12, near.position[1] - 8, near.position[2] - 20};
    EXPECT_NEAR(std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]), 2, 1e-9);
    ViewCamera ortho = sample();
    ortho.parallelProjection = true;
    EXPECT_DOUBLE_EQ(dolly(ortho, 2, 1).parallelScale, 25);
    expectNear(dolly(ortho, 2, 1).position, ortho.position);
}

TEST(CameraMath, LeftHandedScannerFramesAreMirrored) {
    EXPECT_FALSE(isMirrored(nlohmann::json::parse("[[1,0,0],[0,1,0],[0,0,1]]")));
    EXPECT_FALSE(isMirrored(nlohmann::json::parse("[[-1,0,0],[0,-1,0],[0,0,1]]"))); // a rotation
    EXPECT_TRUE(isMirrored(nlohmann::json::parse("[[1,0,0],[0,-1,0],[0,0,1]]")));   // MNI-style NIfTI
    EXPECT_TRUE(isMirrored(nlohmann::json::parse("[[1,0,0],[0,0,1],[0,1,0]]")));
    EXPECT_FALSE(isMirrored(nlohmann::json::parse("\"none\"")));                  // malformed: as is
    EXPECT_FALSE(isMirrored(nlohmann::json::parse("[[1,0,0],[0,1,0]]")));
}

TEST(CameraMath, AnatomicalViewsFollowTheLpsDirections) {
    const nlohmann::json flipped{{"extent", {200, 180, 150}},
                                 {"directions", {{-1, 0, 0}, {0, -1, 0}, {0, 0, 1}}}};
    const ViewCamera a = anatomicalView(sample(), 'A', flipped);
    expectNear(a.focalPoint, {100, 90, 75});
    expectNear(a.position, {100, 138.301138703, 75}); // anterior is +y when y runs to A
    expectNear(a.viewUp, {0, 0, 1});
    const ViewCamera s = anatomicalView(sample(), 'S', flipped);
    expectNear(s.position, {100, 90, 123.301138703});
    expectNear(s.viewUp, {0, 1, 0});
    const nlohmann::json permuted{{"extent", {200, 180, 150}},
                                  {"directions", {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}}}};
    const ViewCamera l = anatomicalView(sample(), 'L', permuted);
    expectNear(l.position, {100, 90, 123.301138703});
    expectNear(l.viewUp, {0, -1, 0});
    // Without directions the volume frame is LPS; an unknown key changes nothing.
    expectNear(patientToVolume(nlohmann::json(), {0, -1, 0}), {0, -1, 0});
    expectNear(anatomicalView(sample(), 'X', flipped).position, sample().position);
}

TEST(CameraMath, CameraJsonRoundTripsAndRejectsBadNumbers) {
    const ViewCamera c = cameraFromJson(cameraToJson(sample()), ViewCamera{}, "t");
    expectNear(c.position, sample().position);
    expectNear(c.viewUp, sample().viewUp);
    EXPECT_EQ(c.parallelScale, 50);
    const ViewCamera partial = cameraFromJson({{"viewAngle", 45}}, sample(), "t");
    EXPECT_EQ(partial.viewAngle, 45);
    expectNear(partial.position, sample().position);
    EXPECT_THROW(cameraFromJson({{"position", {1, 2}}}, {}, "t"), std::exception);
    EXPECT_THROW(cameraFromJson({{"viewAngle", "wide"}}, {}, "t"), std::exception);
    EXPECT_THROW(cameraFromJson(nlohmann::json::array(), {}, "t"), std::exception);
}

} // namespace
} // namespace svr::client
