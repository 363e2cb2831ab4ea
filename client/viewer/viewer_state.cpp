#include "client/viewer/viewer_state.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "client/viewer/dataset_description.h"

namespace svr::client {

using nlohmann::json;

const char* const kKeyHelp =
    "mouse  left drag orbits; right, middle or shift+left drag pans; the wheel zooms\n"
    "m      method: split -> nearest -> linear\n"
    "e      pre-integration on/off (linear: thin transfer-function bands drawn whole)\n"
    "[ ]    halve / double the interactive tau (turns adaptive tau off); t toggles adaptive\n"
    "1..5   the dataset's transfer-function presets\n"
    "r      reset to the default view\n"
    "a p l s i, shift+r   anatomical views: anterior, posterior, left, superior, inferior, right\n"
    "h      this help;  q or Esc quits\n";

namespace {

const char* const kMethods[] = {"split", "nearest", "linear"};

double length3(const Vec3d& v) {
    return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

} // namespace

json ViewerState::hello() const {
    json view{{"size", {mViewport.width, mViewport.height}}};
    if (mCamera) view["camera"] = cameraToJson(*mCamera);
    if (!mMethod.empty()) view["method"] = mMethod;
    if (mPreintegrationTouched) view["preintegration"] = mPreintegration;
    if (mPreset) view["transferFunction"] = *mPreset;
    json settings{{"stillFormat", mStillFormat}};
    if (mSettingsTouched) {
        settings["adaptive"] = mAdaptive;
        if (mTau) settings["tauInteractive"] = *mTau;
    }
    json hello{{"dataset", mDataset}, {"view", view}, {"settings", settings}};
    if (!mToken.empty()) hello["token"] = mToken;
    return hello;
}

void ViewerState::onReady(const json& ready) {
    const json view = ready.value("view", json::object());
    if (!mCamera && view.contains("camera")) {
        try {
            mCamera = cameraFromJson(view["camera"], ViewCamera{}, "ready");
            if (!mReadyCamera) mReadyCamera = mCamera;
        } catch (const std::exception&) {
            // a camera we cannot read: keep none, the server's stays in force
        }
    }
    if (mMethod.empty() && view.contains("method") && view["method"].is_string())
        mMethod = view["method"].get<std::string>();
    if (!mPreintegrationTouched && view.contains("preintegration") && view["preintegration"].is_boolean())
        mPreintegration = view["preintegration"].get<bool>();
    const json settings = ready.value("settings", json::object());
    auto number = [&](const char* key, double fallback) {
        return settings.contains(key) && settings[key].is_number() ? settings[key].get<double>()
                                                                   : fallback;
    };
    mTauMin = number("tauMin", mTauMin);
    mTauMax = number("tauMax", mTauMax);
    if (!mSettingsTouched) {
        mTau = number("tauInteractive", 8);
        if (settings.contains("adaptive") && settings["adaptive"].is_boolean())
            mAdaptive = settings["adaptive"].get<bool>();
    }
    const json limits = ready.value("limits", json::object());
    if (limits.contains("maxImageSide") && limits["maxImageSide"].is_number_integer())
        mMaxSide = std::max(1, limits["maxImageSide"].get<int>());
    mVolume = ready.value("volume", json::object());
}

std::optional<json> ViewerState::setViewport(Size pixels) {
    Size s{std::max(1, pixels.width), std::max(1, pixels.height)};
    const int side = std::max(s.width, s.height);
    if (side > mMaxSide) { // a very large window: frames at the largest size, scaled up
        s.width = std::max(1, int(std::int64_t(s.width) * mMaxSide / side));
        s.height = std::max(1, int(std::int64_t(s.height) * mMaxSide / side));
    }
    if (s == mViewport) return std::nullopt;
    mViewport = s;
    return json{{"type", "viewport"}, {"width", s.width}, {"height", s.height}};
}

json ViewerState::cameraMessage() const {
    return json{{"type", "camera"}, {"camera", cameraToJson(camera())}};
}

double ViewerState::minDistance() const {
    Vec3d extent{1, 1, 1};
    try {
        for (std::size_t i = 0; i < 3; ++i) {
            if (mDescription.is_object() && mDescription.contains("extent"))
                extent[i] = mDescription["extent"].at(i).get<double>();
            else if (mVolume.contains("dims") && mVolume.contains("spacing"))
                extent[i] =
                    mVolume["dims"].at(i).get<double>() * mVolume["spacing"].at(i).get<double>();
        }
    } catch (const json::exception&) {
        extent = {1, 1, 1};
    }
    return 0.01 * length3(extent);
}

std::optional<json> ViewerState::key(char key, bool shift, std::string& note) {
    switch (key) {
    case 'm': {
        json m = cycleMethod();
        note = "method " + mMethod;
        return m;
    }
    case 'e': {
        json m = togglePreintegration();
        note = mPreintegration ? "pre-integration on (drawn by linear only)" : "pre-integration off";
        return m;
    }
    case '[':
    case ']': {
        json m = scaleTau(key == '[' ? 0.5 : 2.0);
        char text[64];
        std::snprintf(text, sizeof text, "interactive tau %g (adaptive off)", tauInteractive());
        note = text;
        return m;
    }
    case 't': {
        json m = toggleAdaptive();
        note = mAdaptive ? "adaptive tau on" : "adaptive tau off";
        return m;
    }
    case 'r':
        return shift ? anatomical('R', note) : resetCamera(note);
    case 'a':
    case 'p':
    case 'l':
    case 's':
    case 'i':
        return anatomical(char(key - 'a' + 'A'), note);
    default:
        if (key >= '1' && key <= '5') return preset(key - '1', note);
        return std::nullopt;
    }
}

json ViewerState::cycleMethod() {
    std::size_t i = 0;
    while (i < 3 && mMethod != kMethods[i])
        ++i;
    mMethod = kMethods[(i + 1) % 3]; // an unknown method starts over at split
    return json{{"type", "method"}, {"method", mMethod}};
}

json ViewerState::togglePreintegration() {
    mPreintegration = !mPreintegration;
    mPreintegrationTouched = true;
    return json{{"type", "view"}, {"view", {{"preintegration", mPreintegration}}}};
}

json ViewerState::scaleTau(double factor) {
    mTau = std::clamp(tauInteractive() * factor, mTauMin, mTauMax);
    mAdaptive = false; // the user's own tau: the server must not adapt it away
    mSettingsTouched = true;
    return json{{"type", "settings"},
                {"settings", {{"tauInteractive", *mTau}, {"adaptive", false}}}};
}

json ViewerState::toggleAdaptive() {
    mAdaptive = !mAdaptive;
    mSettingsTouched = true;
    if (!mTau) mTau = 8;
    return json{{"type", "settings"}, {"settings", {{"adaptive", mAdaptive}}}};
}

std::vector<std::string> ViewerState::presets() const {
    return presetNames(mDescription);
}

std::optional<json> ViewerState::preset(int index, std::string& note) {
    const std::vector<std::string> names = presets();
    if (!hasDescription()) {
        note = "the dataset's presets are not known yet (GET /api/v1/datasets/" + mDataset + ")";
        return std::nullopt;
    }
    if (index < 0 || std::size_t(index) >= names.size()) {
        note = "preset " + std::to_string(index + 1) + ": " + mDataset + " has " +
               std::to_string(names.size()) + " presets";
        return std::nullopt;
    }
    mPreset = names[std::size_t(index)];
    note = "preset " + *mPreset;
    return json{{"type", "transferFunction"}, {"transferFunction", *mPreset}};
}

std::optional<json> ViewerState::resetCamera(std::string& note) {
    std::optional<ViewCamera> reset = mReadyCamera;
    if (hasDescription() && mDescription.contains("defaultView") &&
        mDescription["defaultView"].contains("camera"))
        reset = cameraFromJson(mDescription["defaultView"]["camera"], ViewCamera{}, "defaultView");
    if (!reset) {
        note = "no default view yet";
        return std::nullopt;
    }
    mCamera = reset;
    note = "default view";
    return cameraMessage();
}

std::optional<json> ViewerState::anatomical(char key, std::string& note) {
    if (!hasDescription()) {
        note = "the dataset's orientation is not known yet";
        return std::nullopt;
    }
    mCamera = anatomicalView(camera(), key, mDescription);
    note = std::string("view from ") + key;
    return cameraMessage();
}

} // namespace svr::client
