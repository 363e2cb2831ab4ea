// svr-client's window, the only part that knows SDL2: the newest frame as a texture, scaled to
// fit and letterboxed (interactive frames may be smaller than the viewport with
// resolutionScale), the status bar over the bottom, sizes in pixels for HiDPI outputs
// (SDL_GetRendererOutputSize), a read-back of what is on screen for --screenshot, and SDL's
// events as InputEvents.
#pragma once

#include <cstdint>
#include <string>

#include "client/viewer/camera_controls.h"
#include "client/viewer/layout.h"
#include "image/image.h"

struct SDL_Window;
struct SDL_Renderer;
struct SDL_Texture;

namespace svr::client {

struct InputEvent {
    // Resized: any window event (the viewport may have changed: compare).
    enum class Type { Other, Quit, Resized, MouseDown, MouseUp, MouseMove, Wheel, Key };
    Type type = Type::Other; // Other: a wake-up, an exposure, ...: look at everything again
    MouseButton button = MouseButton::Left;
    bool shift = false;
    double dx = 0, dy = 0;  // MouseMove: points, y down
    double wheelPixels = 0; // Wheel: as a browser's deltaY (positive: towards the user)
    int key = 0;            // Key: ASCII for printable keys, 27 for Esc, else 0
};

class Window {
public:
    // Initialises SDL's video; throws svr::Error (with what to do: DISPLAY, --headless) when no
    // window can be opened.
    Window(const std::string& title, Size size);
    ~Window();
    Window(const Window&) = delete;
    Window& operator=(const Window&) = delete;

    Size outputPixels() const; // the drawable's size in pixels
    Size windowPoints() const; // the window's size in points (mouse coordinates)
    // Pixels per point (1 on ordinary outputs, 2 on most HiDPI ones).
    int pixelRatio() const;

    void setTitle(const std::string& title);
    void setFrame(const Image8& frame); // uploads the newest frame
    void setOverlay(const Image8& bar); // the status bar, drawn at the bottom, full width
    void setMirrored(bool mirrored) { mMirrored = mirrored; } // frames drawn flipped left-right
    bool hasFrame() const { return mFrameSize.width > 0; }
    Size frameSize() const { return mFrameSize; }

    // Draws the frame and the bar into the back buffer; read() then sees them; present() shows.
    void draw();
    Image8 read();
    void present();

    // The next event within `timeoutMs` (false: none came), or one already waiting (poll).
    bool wait(int timeoutMs, InputEvent& event);
    bool poll(InputEvent& event);
    // Any thread: ends a wait() (a frame was decoded, a message came).
    void wake();
    // While a button is down, the mouse reports outside the window too.
    void captureMouse(bool on);

private:
    SDL_Window* mWindow = nullptr;
    SDL_Renderer* mRenderer = nullptr;
    SDL_Texture* mFrame = nullptr;
    SDL_Texture* mOverlay = nullptr;
    Size mFrameSize, mOverlaySize;
    bool mMirrored = false;
    std::uint32_t mWakeEvent = 0;
};

} // namespace svr::client
