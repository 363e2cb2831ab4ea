#include "client/viewer/camera_controls.h"

namespace svr::client {

void CameraControls::begin() {
    if (mActive) return;
    mActive = true;
    mCallbacks.onInteraction(true);
}

void CameraControls::end() {
    if (!mActive) return;
    mActive = false;
    mCallbacks.onInteraction(false);
}

void CameraControls::mouseDown(MouseButton button, bool shift) {
    ++mButtonsDown;
    // The first button decides, as a pointer capture does in the browser.
    if (mMode == Mode::None)
        mMode = button == MouseButton::Left && !shift ? Mode::Orbit : Mode::Pan;
    mWheelEndMs.reset(); // a drag takes over a wheel burst's interaction
    begin();
}

void CameraControls::mouseMove(double dx, double dy, double viewportHeight) {
    if (mMode == Mode::None || (dx == 0 && dy == 0)) return;
    const ViewCamera c = mCallbacks.getCamera();
    mCallbacks.onCamera(mMode == Mode::Orbit ? orbit(c, dx, dy, viewportHeight)
                                             : pan(c, dx, dy, viewportHeight));
}

void CameraControls::mouseUp(MouseButton) {
    if (mButtonsDown == 0) return; // pressed outside the window
    if (--mButtonsDown > 0) return;
    mMode = Mode::None;
    end();
}

void CameraControls::wheel(double pixels, double nowMs) {
    if (pixels == 0) return;
    if (mButtonsDown == 0) {
        begin();
        mWheelEndMs = nowMs + kWheelEndMs;
    }
    mCallbacks.onCamera(
        dolly(mCallbacks.getCamera(), wheelFactor(pixels), mCallbacks.minDistance()));
}

void CameraControls::tick(double nowMs) {
    if (!mWheelEndMs || nowMs < *mWheelEndMs) return;
    mWheelEndMs.reset();
    if (mButtonsDown == 0) end();
}

} // namespace svr::client
