#include "client/viewer/viewer_app.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <future>
#include <mutex>
#include <vector>

#include "client/core/stream_frame.h"
#include "client/viewer/camera_controls.h"
#include "client/viewer/camera_math.h"
#include "client/viewer/dataset_description.h"
#include "client/viewer/frame_decoder.h"
#include "client/viewer/status_line.h"
#include "client/viewer/stream_connection.h"
#include "client/viewer/viewer_state.h"
#include "client/viewer/window.h"
#include "core/error.h"
#include "image/image.h"

namespace svr::client {

namespace {

using nlohmann::json;

constexpr std::uint32_t kRedrawMs = 250; // the status bar's rates refresh this often

class ViewerApp {
public:
    explicit ViewerApp(const ClientOptions& o)
        : mOptions(o), mState(o.dataset, o.token, o.method, o.stillFormat),
          mWindow("svr-client: " + o.dataset + " on " + o.server.hostHeader(), {o.width, o.height}),
          mDecoder([this] { mWindow.wake(); }),
          mConnection(o.server, handlers(), ConnectionPolicy{}),
          mControls({[this] { return mState.camera(); },
                     [this](const ViewCamera& c) {
                         mState.setCamera(c);
                         mCameraDirty = true;
                     },
                     [this](bool start) { interaction(start); },
                     [this] { return mState.minDistance(); }}) {}

    int run() {
        mState.setViewport(mWindow.outputPixels());
        mConnection.setHello(mState.hello());
        mConnection.start();
        mDescription = fetchAsync();
        const double started = StreamConnection::nowMs();
        while (!mQuit) {
            const double now = StreamConnection::nowMs();
            std::uint32_t wait = kRedrawMs;
            if (auto deadline = mControls.nextDeadlineMs())
                wait = std::uint32_t(std::clamp(*deadline - now, 1.0, double(kRedrawMs)));
            InputEvent e;
            if (mWindow.wait(int(wait), e)) {
                handle(e);
                while (mWindow.poll(e))
                    handle(e);
            }
            step();
            if (mOptions.exitAfterScreenshot && !mScreenshotDone &&
                StreamConnection::nowMs() - started > mOptions.timeoutS * 1000) {
                std::fprintf(stderr,
                             "svr-client: no final frame on screen within %.0f s (%s); raise "
                             "--timeout or check the server\n",
                             mOptions.timeoutS, mStatus.text(StreamConnection::nowMs()).c_str());
                return 1;
            }
        }
        return mExit;
    }

private:
    StreamHandlers handlers() {
        StreamHandlers h;
        h.onText = [this](const json& m) { inbox([&] { mTexts.push_back(m); }); };
        h.onState = [this](const LinkEvent& e) { inbox([&] { mStates.push_back(e); }); };
        h.onBinary = [this](std::string&& data) {
            const double now = StreamConnection::nowMs();
            mStatus.bytes(data.size(), now);
            try {
                ReceivedFrame f{parseFrameMessage(data), now, data.size()};
                mDecoder.submit(std::move(f));
            } catch (const std::exception& e) {
                std::fprintf(stderr, "svr-client: a frame did not parse: %s\n", e.what());
            }
        };
        return h;
    }

    template <class F> void inbox(F&& f) {
        {
            std::lock_guard<std::mutex> lock(mInboxMutex);
            f();
        }
        mWindow.wake();
    }

    std::future<json> fetchAsync() {
        return std::async(std::launch::async, [server = mOptions.server, dataset = mOptions.dataset,
                                               token = mOptions.token] {
            return fetchDatasetDescription(server, dataset, token, std::chrono::seconds(5));
        });
    }

    void handle(const InputEvent& e) {
        using Type = InputEvent::Type;
        switch (e.type) {
        case Type::Quit:
            mQuit = true;
            return;
        case Type::Resized:
            if (auto m = mState.setViewport(mWindow.outputPixels())) send(*m);
            mRedraw = true;
            return;
        case Type::MouseDown:
            mWindow.captureMouse(true);
            mControls.mouseDown(e.button, e.shift);
            return;
        case Type::MouseUp:
            mControls.mouseUp(e.button);
            if (!mControls.active()) mWindow.captureMouse(false);
            return;
        case Type::MouseMove:
            mControls.mouseMove(mMirrored ? -e.dx : e.dx, e.dy, mWindow.windowPoints().height);
            return;
        case Type::Wheel:
            mControls.wheel(e.wheelPixels, StreamConnection::nowMs());
            return;
        case Type::Key:
            key(e.key, e.shift);
            return;
        case Type::Other:
            mRedraw = true; // exposed, or woken: step() looks at everything
            return;
        }
    }

    void key(int k, bool shift) {
        if (k == 'q' || k == 27) {
            mQuit = true;
            return;
        }
        if (k == 'h') {
            std::fputs(kKeyHelp, stdout);
            std::fflush(stdout);
            return;
        }
        if (k < 32) return;
        std::string note;
        std::optional<json> message;
        try {
            message = mState.key(char(k), shift, note);
        } catch (const std::exception& e) {
            note = e.what();
        }
        if (message) {
            send(*message);
            if (!mControls.active()) interaction(false); // a one-off change refines at once
        }
        if (!note.empty()) std::printf("svr-client: %s\n", note.c_str());
        std::fflush(stdout);
    }

    void send(const json& message) {
        mConnection.sendInput(message);
        mConnection.setHello(mState.hello());
    }

    // One camera input per turn of the loop, however many motions came.
    void flushCamera() {
        if (!mCameraDirty) return;
        mCameraDirty = false;
        send(mState.cameraMessage());
    }

    // The end goes after the last camera, so the server refines the view the user stopped at.
    void interaction(bool start) {
        if (!start) flushCamera();
        mConnection.sendInteraction(start);
    }

    void step() {
        mControls.tick(StreamConnection::nowMs());
        flushCamera();
        takeMessages();
        if (mDescription.valid() &&
            mDescription.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
            try {
                const json description = mDescription.get();
                mState.setDescription(description);
                mMirrored = isMirrored(description.value("directions", json()));
                mWindow.setMirrored(mMirrored);
                mRedraw = true;
            } catch (const std::exception& e) {
                std::fprintf(stderr, "svr-client: %s (presets and anatomical views are off)\n",
                             e.what());
            }
        }
        const double now = StreamConnection::nowMs();
        if (auto frame = mDecoder.take()) {
            mWindow.setFrame(frame->image);
            mStatus.frameShown(frame->header, now);
            mShown = std::move(frame->header);
            mRedraw = true;
        }
        if (mRedraw || now - mLastDraw >= kRedrawMs) draw(now);
    }

    void takeMessages() {
        std::vector<json> texts;
        std::vector<LinkEvent> states;
        {
            std::lock_guard<std::mutex> lock(mInboxMutex);
            texts.swap(mTexts);
            states.swap(mStates);
        }
        for (const LinkEvent& e : states)
            linkState(e);
        for (const json& m : texts) {
            const std::string type = m.value("type", "");
            if (type == "ready") {
                mState.onReady(m);
                mStatus.setVolume(m.value("volume", json()));
                mConnection.setHello(mState.hello());
                // A viewport that changed while disconnected, or was clamped by maxImageSide.
                if (auto v = mState.setViewport(mWindow.outputPixels())) send(*v);
                if (!mState.hasDescription() && !mDescription.valid()) mDescription = fetchAsync();
            } else if (type == "error" || type == "notice") {
                std::fprintf(stderr, "svr-client: the server: %s\n",
                             m.value("message", std::string("?")).c_str());
            }
        }
    }

    void linkState(const LinkEvent& e) {
        mStatus.setConnection(describe(e, mOptions.server));
        if (e.state == LinkState::Retrying)
            std::fprintf(stderr, "svr-client: %s; %s\n", e.detail.c_str(),
                         describe(e, mOptions.server).c_str());
        if (e.state == LinkState::Refused || e.state == LinkState::Failed) {
            std::fprintf(stderr, "svr-client: %s (check --dataset and --token)\n",
                         e.detail.c_str());
            if (mOptions.exitAfterScreenshot) mQuit = true, mExit = 1;
        }
    }

    void draw(double now) {
        mRedraw = false;
        mLastDraw = now;
        const Size out = mWindow.outputPixels();
        mWindow.setOverlay(mStatus.render(out.width, mWindow.pixelRatio(), now));
        mWindow.draw();
        if (!mOptions.screenshot.empty() && !mScreenshotDone && screenshotReady(out)) {
            const Image8 shot = mWindow.read();
            writePng(mOptions.screenshot, shot.rgba.data(), shot.width, shot.height);
            mScreenshotDone = true;
            std::printf("svr-client: wrote %s (%dx%d, the first final frame)\n",
                        mOptions.screenshot.c_str(), shot.width, shot.height);
            std::fflush(stdout);
            if (mOptions.exitAfterScreenshot) mQuit = true;
        }
        mWindow.present();
    }

    // The first final frame that fills the window (not one of a size since resized away).
    bool screenshotReady(Size out) const {
        return mWindow.hasFrame() && mShown.value("final", false) && mWindow.frameSize() == out;
    }

    const ClientOptions& mOptions;
    ViewerState mState;
    StatusLine mStatus;
    Window mWindow;
    std::mutex mInboxMutex; // what the network thread hands over
    std::vector<json> mTexts;
    std::vector<LinkEvent> mStates;
    // Declared after what their threads use, so they stop first.
    FrameDecoder mDecoder;
    StreamConnection mConnection;
    CameraControls mControls;
    std::future<json> mDescription;
    bool mMirrored = false; // a left-handed scanner frame: shown flipped, motion flipped too
    json mShown = json::object();
    bool mQuit = false, mRedraw = true, mCameraDirty = false, mScreenshotDone = false;
    int mExit = 0;
    double mLastDraw = -1e9;
};

} // namespace

int runViewer(const ClientOptions& options) {
    ViewerApp app(options);
    return app.run();
}

} // namespace svr::client
