// Mouse and wheel to camera moves and interaction start/end, as the browser viewer does it.
#include <gtest/gtest.h>

#include <vector>

#include "client/viewer/camera_controls.h"

namespace svr::client {
namespace {

struct Recorder {
    ViewCamera camera;
    std::vector<bool> interactions;
    int cameras = 0;
    CameraControls controls{{[this] { return camera; },
                             [this](const ViewCamera& c) {
                                 camera = c;
                                 ++cameras;
                             },
                             [this](bool start) { interactions.push_back(start); },
                             [] { return 1.0; }}};
    Recorder() {
        camera.position = {0, -100, 0};
        camera.viewUp = {0, 0, 1};
    }
};

TEST(CameraControls, LeftDragOrbitsBetweenStartAndEnd) {
    Recorder r;
    r.controls.mouseDown(MouseButton::Left, false);
    r.controls.mouseMove(100, 0, 400);
    r.controls.mouseMove(0, 0, 400); // no movement, no camera
    r.controls.mouseUp(MouseButton::Left);
    EXPECT_EQ(r.interactions, (std::vector<bool>{true, false}));
    EXPECT_EQ(r.cameras, 1);
    const ViewCamera want = orbit(Recorder().camera, 100, 0, 400);
    EXPECT_NEAR(r.camera.position[0], want.position[0], 1e-9);
    EXPECT_NEAR(r.camera.focalPoint[0], 0, 1e-9); // orbiting keeps the focal point
}

TEST(CameraControls, RightMiddleAndShiftDragPan) {
    for (auto [button, shift] :
         {std::pair{MouseButton::Right, false}, std::pair{MouseButton::Middle, false},
          std::pair{MouseButton::Left, true}}) {
        Recorder r;
        r.controls.mouseDown(button, shift);
        r.controls.mouseMove(10, 0, 400);
        r.controls.mouseUp(button);
        EXPECT_NE(r.camera.focalPoint[0], 0) << "pan moves the focal point";
        EXPECT_EQ(r.interactions, (std::vector<bool>{true, false}));
    }
}

TEST(CameraControls, TheInteractionEndsWithTheLastButton) {
    Recorder r;
    r.controls.mouseDown(MouseButton::Left, false);
    r.controls.mouseDown(MouseButton::Right, false);
    r.controls.mouseUp(MouseButton::Right);
    EXPECT_EQ(r.interactions, (std::vector<bool>{true}));
    r.controls.mouseUp(MouseButton::Left);
    r.controls.mouseUp(MouseButton::Left); // a release without a press (pressed outside)
    EXPECT_EQ(r.interactions, (std::vector<bool>{true, false}));
}

TEST(CameraControls, AWheelBurstEnds250MsAfterItsLastEvent) {
    Recorder r;
    r.controls.wheel(-100, 1000);
    r.controls.wheel(-100, 1100);
    EXPECT_EQ(r.cameras, 2);
    EXPECT_LT(r.camera.position[1], 0);
    EXPECT_GT(r.camera.position[1], -100); // scrolling away from the user comes closer
    ASSERT_TRUE(r.controls.nextDeadlineMs());
    EXPECT_DOUBLE_EQ(*r.controls.nextDeadlineMs(), 1100 + CameraControls::kWheelEndMs);
    r.controls.tick(1300);
    EXPECT_EQ(r.interactions, (std::vector<bool>{true}));
    r.controls.tick(1350);
    EXPECT_EQ(r.interactions, (std::vector<bool>{true, false}));
    EXPECT_FALSE(r.controls.nextDeadlineMs());
}

TEST(CameraControls, ADragTakesOverAWheelBurst) {
    Recorder r;
    r.controls.wheel(50, 0);
    r.controls.mouseDown(MouseButton::Left, false);
    r.controls.tick(1000); // the wheel's end does not cut the drag short
    EXPECT_EQ(r.interactions, (std::vector<bool>{true}));
    r.controls.mouseUp(MouseButton::Left);
    EXPECT_EQ(r.interactions, (std::vector<bool>{true, false}));
}

} // namespace
} // namespace svr::client
