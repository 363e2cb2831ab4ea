// Mouse and wheel to camera moves, as the browser viewer's camera_controls.js: left drag
// orbits, right, middle or shift drag pans, the wheel dollies. Reports each new camera and when
// an interaction starts (button down, first wheel event) and ends (last button up, 250 ms after
// the last wheel event), so the server sends interactive frames while the user moves and
// refines as soon as they stop. No SDL here: the window turns its events into these calls.
#pragma once

#include <functional>
#include <optional>

#include "client/viewer/camera_math.h"

namespace svr::client {

enum class MouseButton { Left, Middle, Right };

class CameraControls {
public:
    static constexpr double kWheelEndMs = 250;

    struct Callbacks {
        std::function<ViewCamera()> getCamera;
        std::function<void(const ViewCamera&)> onCamera;
        std::function<void(bool start)> onInteraction;
        std::function<double()> minDistance;
    };
    explicit CameraControls(Callbacks callbacks) : mCallbacks(std::move(callbacks)) {}

    void mouseDown(MouseButton button, bool shift);
    // dx, dy in window points (y down); viewportHeight in the same points.
    void mouseMove(double dx, double dy, double viewportHeight);
    void mouseUp(MouseButton button);
    // `pixels` scrolled as a browser's deltaY (positive moves away); nowMs: the client clock.
    void wheel(double pixels, double nowMs);
    // Ends a wheel burst once kWheelEndMs have passed since its last event.
    void tick(double nowMs);
    // When tick() has something to do, or nothing (the event loop's wait).
    std::optional<double> nextDeadlineMs() const { return mWheelEndMs; }
    bool active() const { return mActive; }

private:
    enum class Mode { None, Orbit, Pan };
    void begin();
    void end();

    Callbacks mCallbacks;
    Mode mMode = Mode::None;
    int mButtonsDown = 0;
    bool mActive = false;
    std::optional<double> mWheelEndMs;
};

} // namespace svr::client
