// What the window's client owns of the view (camera, method, pre-integration, preset,
// interactive tau, the viewport) and what the keys do to it. Every change gives the stream message to send, and
// hello() is the whole state, so a reconnection restores the view as the user left it. No SDL:
// tests drive it directly.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "client/viewer/camera_math.h"
#include "client/viewer/layout.h"

namespace svr::client {

// The window's keys and mouse, for --help and the h key.
extern const char* const kKeyHelp;

class ViewerState {
public:
    ViewerState(std::string dataset, std::string token, std::string method, std::string stillFormat)
        : mDataset(std::move(dataset)), mToken(std::move(token)), mMethod(std::move(method)),
          mStillFormat(std::move(stillFormat)) {}

    // The hello for the next connection (docs/PROTOCOL.md): dataset, token, the view as it is
    // (the server's default for what the client does not know yet), settings.
    nlohmann::json hello() const;
    // A `ready`: adopts the server's camera, method, pre-integration and tau where the client has
    // none, and the largest frame side it takes.
    void onReady(const nlohmann::json& ready);
    void setDescription(nlohmann::json description) { mDescription = std::move(description); }
    bool hasDescription() const { return mDescription.is_object(); }

    // The viewport in pixels, clamped to the server's maxImageSide (aspect kept); the viewport
    // message when it changed.
    std::optional<nlohmann::json> setViewport(Size pixels);
    Size viewport() const { return mViewport; }

    bool hasCamera() const { return mCamera.has_value(); }
    ViewCamera camera() const { return mCamera.value_or(ViewCamera{}); }
    void setCamera(const ViewCamera& c) { mCamera = c; }
    nlohmann::json cameraMessage() const;
    double minDistance() const;

    // A key of the window (m e [ ] t r R a p l s i 1..5, as kKeyHelp says): the message to send,
    // or nothing; `note` says what happened or why not. Other keys do nothing.
    std::optional<nlohmann::json> key(char key, bool shift, std::string& note);

    // What the keys do. Each returns the message to send, or nothing with `note` saying why.
    nlohmann::json cycleMethod();           // m: split -> nearest -> linear
    nlohmann::json togglePreintegration();  // e
    nlohmann::json scaleTau(double factor); // [ ]: halve, double (adaptive off)
    nlohmann::json toggleAdaptive();        // t
    std::optional<nlohmann::json> preset(int index, std::string& note);    // 1..5 (0-based here)
    std::optional<nlohmann::json> resetCamera(std::string& note);          // r
    std::optional<nlohmann::json> anatomical(char key, std::string& note); // A P L R S I

    const std::string& method() const { return mMethod; }
    bool preintegration() const { return mPreintegration; }
    double tauInteractive() const { return mTau.value_or(8); }
    bool adaptive() const { return mAdaptive; }
    std::vector<std::string> presets() const;

private:
    std::string mDataset, mToken, mMethod, mStillFormat;
    std::optional<ViewCamera> mCamera;
    std::optional<std::string> mPreset;
    std::optional<double> mTau;
    bool mAdaptive = true, mSettingsTouched = false;
    bool mPreintegration = false, mPreintegrationTouched = false;
    double mTauMin = 1, mTauMax = 64;
    int mMaxSide = 4096;
    Size mViewport{960, 640};
    nlohmann::json mDescription;            // GET /api/v1/datasets/NAME, once it came
    nlohmann::json mVolume;                 // the ready's {dims, spacing}
    std::optional<ViewCamera> mReadyCamera; // the first ready's camera: reset without a description
};

} // namespace svr::client
