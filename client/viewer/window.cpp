#include "client/viewer/window.h"

#include <SDL.h>

#include <algorithm>
#include <cstdlib>

#include "core/error.h"

namespace svr::client {

namespace {

[[noreturn]] void sdlFail(const std::string& what) {
    throw Error(what + ": " + SDL_GetError());
}

// A streaming RGBA texture of `size`, replacing `texture` when its size differs.
SDL_Texture* ensureTexture(SDL_Renderer* renderer, SDL_Texture* texture, Size& have, Size want) {
    if (texture && have == want) return texture;
    if (texture) SDL_DestroyTexture(texture);
    texture = SDL_CreateTexture(renderer, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING,
                                want.width, want.height);
    if (!texture)
        sdlFail("cannot create a " + std::to_string(want.width) + "x" +
                std::to_string(want.height) + " texture");
    have = want;
    return texture;
}

bool set(const char* name) {
    const char* v = std::getenv(name);
    return v && *v;
}

} // namespace

Window::Window(const std::string& title, Size size) {
    // Without a display SDL falls back to its invisible offscreen driver: say so instead (an
    // explicit SDL_VIDEODRIVER, offscreen included, is the user's choice).
    const char* const kNoDisplay =
        "run it in a desktop session or under xvfb-run, or use --headless";
    const bool chosen = set("SDL_VIDEODRIVER");
    if (!chosen && !set("DISPLAY") && !set("WAYLAND_DISPLAY"))
        throw Error(std::string("no display to open a window on (DISPLAY is not set): ") +
                    kNoDisplay);
    // X only (no Wayland or console probes, and their noise, when X is what there is).
    if (!chosen && !set("WAYLAND_DISPLAY")) SDL_SetHint(SDL_HINT_VIDEODRIVER, "x11");
    if (SDL_InitSubSystem(SDL_INIT_VIDEO) != 0)
        throw Error(std::string("cannot open a window (") + SDL_GetError() + "): " + kNoDisplay);
    const std::string driver = SDL_GetCurrentVideoDriver() ? SDL_GetCurrentVideoDriver() : "";
    if (!chosen && (driver == "offscreen" || driver == "dummy")) {
        SDL_QuitSubSystem(SDL_INIT_VIDEO);
        const char* display = std::getenv("DISPLAY");
        throw Error("cannot open a window: the display " + std::string(display ? display : "") +
                    " does not answer; " + kNoDisplay);
    }
    SDL_SetHint(SDL_HINT_RENDER_SCALE_QUALITY, "1"); // bilinear when a frame is scaled up
    mWindow =
        SDL_CreateWindow(title.c_str(), SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, size.width,
                         size.height, SDL_WINDOW_RESIZABLE | SDL_WINDOW_ALLOW_HIGHDPI);
    if (!mWindow) {
        SDL_QuitSubSystem(SDL_INIT_VIDEO);
        sdlFail("cannot open a window");
    }
    mRenderer = SDL_CreateRenderer(mWindow, -1, 0); // accelerated if there is one, else software
    if (!mRenderer) {
        SDL_DestroyWindow(mWindow);
        SDL_QuitSubSystem(SDL_INIT_VIDEO);
        sdlFail("cannot create a renderer for the window");
    }
    mWakeEvent = SDL_RegisterEvents(1);
}

Window::~Window() {
    if (mOverlay) SDL_DestroyTexture(mOverlay);
    if (mFrame) SDL_DestroyTexture(mFrame);
    SDL_DestroyRenderer(mRenderer);
    SDL_DestroyWindow(mWindow);
    SDL_QuitSubSystem(SDL_INIT_VIDEO);
}

Size Window::outputPixels() const {
    Size s;
    if (SDL_GetRendererOutputSize(mRenderer, &s.width, &s.height) != 0)
        SDL_GetWindowSize(mWindow, &s.width, &s.height);
    return s;
}

Size Window::windowPoints() const {
    Size s;
    SDL_GetWindowSize(mWindow, &s.width, &s.height);
    return s;
}

int Window::pixelRatio() const {
    const Size p = outputPixels(), w = windowPoints();
    return w.height > 0 ? std::max(1, (p.height + w.height / 2) / w.height) : 1;
}

void Window::setTitle(const std::string& title) {
    SDL_SetWindowTitle(mWindow, title.c_str());
}

void Window::setFrame(const Image8& frame) {
    mFrame = ensureTexture(mRenderer, mFrame, mFrameSize, {frame.width, frame.height});
    SDL_SetTextureBlendMode(mFrame, SDL_BLENDMODE_NONE); // frames are opaque over black
    if (SDL_UpdateTexture(mFrame, nullptr, frame.rgba.data(), frame.width * 4) != 0)
        sdlFail("cannot upload a frame");
}

void Window::setOverlay(const Image8& bar) {
    mOverlay = ensureTexture(mRenderer, mOverlay, mOverlaySize, {bar.width, bar.height});
    SDL_SetTextureBlendMode(mOverlay, SDL_BLENDMODE_BLEND);
    if (SDL_UpdateTexture(mOverlay, nullptr, bar.rgba.data(), bar.width * 4) != 0)
        sdlFail("cannot upload the status bar");
}

void Window::draw() {
    SDL_SetRenderDrawColor(mRenderer, 0, 0, 0, 255);
    SDL_RenderClear(mRenderer);
    const Size out = outputPixels();
    if (mFrame) {
        const Rect r = letterbox(mFrameSize, out);
        const SDL_Rect dst{r.x, r.y, r.width, r.height};
        SDL_RenderCopyEx(mRenderer, mFrame, nullptr, &dst, 0.0, nullptr,
                         mMirrored ? SDL_FLIP_HORIZONTAL : SDL_FLIP_NONE);
    }
    if (mOverlay) {
        const SDL_Rect dst{0, out.height - mOverlaySize.height, mOverlaySize.width,
                           mOverlaySize.height};
        SDL_RenderCopy(mRenderer, mOverlay, nullptr, &dst);
    }
}

Image8 Window::read() {
    Image8 image;
    const Size out = outputPixels();
    image.width = out.width;
    image.height = out.height;
    image.rgba.resize(std::size_t(out.width) * std::size_t(out.height) * 4);
    if (SDL_RenderReadPixels(mRenderer, nullptr, SDL_PIXELFORMAT_RGBA32, image.rgba.data(),
                             out.width * 4) != 0)
        sdlFail("cannot read the window's pixels back");
    for (std::size_t i = 3; i < image.rgba.size(); i += 4)
        image.rgba[i] = 255; // what is on screen is opaque
    return image;
}

void Window::present() {
    SDL_RenderPresent(mRenderer);
}

namespace {

MouseButton button(std::uint8_t b) {
    return b == SDL_BUTTON_LEFT     ? MouseButton::Left
           : b == SDL_BUTTON_MIDDLE ? MouseButton::Middle
                                    : MouseButton::Right;
}

InputEvent translate(const SDL_Event& e) {
    InputEvent out;
    using Type = InputEvent::Type;
    switch (e.type) {
    case SDL_QUIT:
        out.type = Type::Quit;
        break;
    case SDL_WINDOWEVENT: // sizes, exposure, a move to a display of another pixel ratio
        out.type = Type::Resized;
        break;
    case SDL_MOUSEBUTTONDOWN:
    case SDL_MOUSEBUTTONUP:
        out.type = e.type == SDL_MOUSEBUTTONDOWN ? Type::MouseDown : Type::MouseUp;
        out.button = button(e.button.button);
        out.shift = (SDL_GetModState() & KMOD_SHIFT) != 0;
        break;
    case SDL_MOUSEMOTION:
        out.type = Type::MouseMove;
        out.dx = e.motion.xrel;
        out.dy = e.motion.yrel;
        break;
    case SDL_MOUSEWHEEL: {
        // SDL: y > 0 scrolls away from the user; a browser's deltaY is the opposite, ~100
        // pixels a notch.
        const double y =
            e.wheel.direction == SDL_MOUSEWHEEL_FLIPPED ? -e.wheel.preciseY : e.wheel.preciseY;
        out.type = Type::Wheel;
        out.wheelPixels = -y * 100;
        break;
    }
    case SDL_KEYDOWN:
        if (e.key.repeat) break;
        out.type = Type::Key;
        out.shift = (e.key.keysym.mod & KMOD_SHIFT) != 0;
        // SDL's keycodes of printable keys are their ASCII characters; Esc is 27.
        if (e.key.keysym.sym >= 27 && e.key.keysym.sym <= 126) out.key = int(e.key.keysym.sym);
        break;
    default:
        break;
    }
    return out;
}

} // namespace

bool Window::wait(int timeoutMs, InputEvent& event) {
    SDL_Event e;
    if (!SDL_WaitEventTimeout(&e, timeoutMs)) return false;
    event = translate(e);
    return true;
}

bool Window::poll(InputEvent& event) {
    SDL_Event e;
    if (!SDL_PollEvent(&e)) return false;
    event = translate(e);
    return true;
}

void Window::wake() {
    SDL_Event e{};
    e.type = mWakeEvent;
    SDL_PushEvent(&e); // SDL_PushEvent is thread-safe
}

void Window::captureMouse(bool on) {
    SDL_CaptureMouse(on ? SDL_TRUE : SDL_FALSE);
}

} // namespace svr::client
