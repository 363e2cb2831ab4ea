#include "client/core/camera_path.h"

#include <cmath>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "render/json_checks.h"
#include "render/view_json.h"

namespace svr::client {

using nlohmann::json;
namespace checks = svr::json_checks;

namespace {

using V3 = std::array<double, 3>;

V3 add(V3 a, V3 b) {
    return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
V3 sub(V3 a, V3 b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
V3 scale(V3 a, double s) {
    return {a[0] * s, a[1] * s, a[2] * s};
}
double dot(V3 a, V3 b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
V3 cross(V3 a, V3 b) {
    return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
V3 normalised(V3 a) {
    const double n = std::sqrt(dot(a, a));
    return n > 0 ? scale(a, 1.0 / n) : V3{0, 0, 1};
}

// Rodrigues: `p` rotated by `angle` radians about the unit axis `k` through `centre`.
V3 rotateAbout(V3 p, V3 centre, V3 k, double angle) {
    const V3 v = sub(p, centre);
    const double c = std::cos(angle), s = std::sin(angle);
    const V3 r = add(add(scale(v, c), scale(cross(k, v), s)), scale(k, dot(k, v) * (1 - c)));
    return add(centre, r);
}

V3 vec(const json& camera, const char* key, const std::string& what) {
    if (!camera.contains(key)) throw Error(what + ": defaultView.camera has no " + key);
    const Vec3 v = checks::vec3(camera[key], what, std::string("camera.") + key);
    return {double(v.x), double(v.y), double(v.z)};
}

json cameraJson(const json& base, V3 position, V3 focal) {
    json c = base;
    c["position"] = position;
    c["focalPoint"] = focal;
    return c;
}

// Smooth 0 -> 1 (no jump in speed at a burst's ends).
double ease(double t) {
    return 0.5 - 0.5 * std::cos(M_PI * t);
}

void checkCommon(int bursts, int steps, double stepMs, double stillMs) {
    if (bursts < 1 || bursts > 10000 || steps < 1 || steps > 100000)
        throw Error("camera path: bursts and steps per burst must be positive");
    if (!(stepMs >= 0) || !(stillMs >= 0) || !std::isfinite(stepMs) || !std::isfinite(stillMs))
        throw Error("camera path: step and still times must be finite and >= 0");
}

// The timing both generators share: `bursts` bursts of `steps` camera steps `stepMs` apart,
// "start" with the first, "end" right after the last (as a viewer sends it on pointer up), then
// `stillMs` without input; a last step with neither view nor interaction marks the end of the
// last still period. cameraAt(burst, step) gives each step's camera.
template <class CameraAt>
CameraPath burstPath(int bursts, int steps, double stepMs, double stillMs, CameraAt cameraAt) {
    CameraPath path;
    double t = 0;
    for (int b = 0; b < bursts; ++b) {
        for (int i = 0; i < steps; ++i) {
            PathStep s;
            s.timeMs = t + double(i) * stepMs;
            s.view = json{{"camera", cameraAt(b, i)}};
            if (i == 0) s.interaction = "start";
            path.steps.push_back(std::move(s));
        }
        path.steps.push_back({path.steps.back().timeMs, std::nullopt, "end"});
        t = path.steps.back().timeMs + stillMs;
    }
    path.steps.push_back({t, std::nullopt, std::nullopt});
    return path;
}

} // namespace

std::size_t CameraPath::viewCount() const {
    std::size_t n = 0;
    for (const auto& s : steps)
        n += s.view.has_value();
    return n;
}

CameraPath parseCameraPath(const json& j, const std::string& what) {
    if (!j.is_array()) throw fileError(what, "a camera path must be a JSON array of steps");
    if (j.empty()) throw fileError(what, "the camera path has no steps");
    CameraPath path;
    // Each view is applied over the views before it, as the server applies a session's inputs,
    // so a step may give only what changes.
    View current;
    double last = 0;
    for (std::size_t i = 0; i < j.size(); ++i) {
        const std::string where = what + ": step " + std::to_string(i);
        const json& s = j[i];
        checks::onlyKeys(s, where, "the step", {"timeMs", "view", "interaction"});
        if (!s.contains("timeMs")) throw Error(where + ": timeMs is missing");
        PathStep step;
        step.timeMs = checks::number(s["timeMs"], where, "timeMs");
        if (step.timeMs < 0 || step.timeMs < last)
            throw Error(where + ": timeMs " + std::to_string(step.timeMs) +
                        " goes back in time (times must be >= 0 and non-decreasing)");
        last = step.timeMs;
        if (s.contains("view")) {
            if (!s["view"].is_object()) throw Error(where + ": view must be an object");
            try {
                current = parseView(s["view"], current, "view");
            } catch (const std::exception& e) {
                throw Error(where + ": " + e.what());
            }
            step.view = s["view"];
        }
        if (s.contains("interaction")) {
            const std::string state = checks::string(s["interaction"], where, "interaction", 16);
            if (state != "start" && state != "end")
                throw Error(where + ": interaction must be \"start\" or \"end\", not \"" + state +
                            "\"");
            step.interaction = state;
        }
        path.steps.push_back(std::move(step));
    }
    return path;
}

CameraPath loadCameraPath(const std::string& file) {
    std::ifstream f(file, std::ios::binary);
    if (!f) throw fileError(file, "cannot open the camera path: " + errnoText());
    std::ostringstream text;
    text << f.rdbuf();
    json j = json::parse(text.str(), nullptr, false);
    if (j.is_discarded())
        throw fileError(file, "not valid JSON (a camera path is a JSON array of steps)");
    return parseCameraPath(j, file);
}

json cameraPathToJson(const CameraPath& path) {
    json out = json::array();
    for (const auto& s : path.steps) {
        json j{{"timeMs", s.timeMs}};
        if (s.interaction) j["interaction"] = *s.interaction;
        if (s.view) j["view"] = *s.view;
        out.push_back(std::move(j));
    }
    return out;
}

DatasetFrame datasetFrameFromDescription(const json& d, const std::string& what) {
    if (!d.is_object() || !d.contains("extent") || !d.contains("defaultView") ||
        !d["defaultView"].is_object() || !d["defaultView"].contains("camera"))
        throw Error(what + ": a dataset description needs extent and defaultView.camera "
                           "(GET /api/v1/datasets/NAME)");
    DatasetFrame frame;
    const Vec3 e = checks::vec3(d["extent"], what, "extent");
    frame.extent = {double(e.x), double(e.y), double(e.z)};
    frame.camera = d["defaultView"]["camera"];
    checks::onlyKeys(
        frame.camera, what, "defaultView.camera",
        {"position", "focalPoint", "viewUp", "viewAngle", "parallelProjection", "parallelScale"});
    vec(frame.camera, "position", what);
    vec(frame.camera, "focalPoint", what);
    vec(frame.camera, "viewUp", what);
    return frame;
}

CameraPath orbitPath(const DatasetFrame& frame, const OrbitOptions& o) {
    checkCommon(o.bursts, o.stepsPerBurst, o.stepMs, o.stillMs);
    if (!std::isfinite(o.degreesPerBurst))
        throw Error("camera path: degrees per burst must be finite");
    const V3 centre = scale(frame.extent, 0.5);
    const V3 position = vec(frame.camera, "position", "camera path");
    const V3 focal = vec(frame.camera, "focalPoint", "camera path");
    const V3 axis = normalised(vec(frame.camera, "viewUp", "camera path"));
    const double stepAngle = o.degreesPerBurst * M_PI / 180.0 / double(o.stepsPerBurst);
    return burstPath(o.bursts, o.stepsPerBurst, o.stepMs, o.stillMs, [&](int b, int i) {
        const double angle = stepAngle * double(b * o.stepsPerBurst + i + 1);
        return cameraJson(frame.camera, rotateAbout(position, centre, axis, angle),
                          rotateAbout(focal, centre, axis, angle));
    });
}

CameraPath zoomPanPath(const DatasetFrame& frame, const ZoomPanOptions& o) {
    checkCommon(o.bursts, o.stepsPerBurst, o.stepMs, o.stillMs);
    if (!(o.zoomFactor > 0.05 && o.zoomFactor <= 10) || !std::isfinite(o.panFraction))
        throw Error(
            "camera path: the zoom factor must be in (0.05, 10] and the pan fraction finite");
    const V3 position = vec(frame.camera, "position", "camera path");
    const V3 focal = vec(frame.camera, "focalPoint", "camera path");
    const V3 up = normalised(vec(frame.camera, "viewUp", "camera path"));
    const V3 right = normalised(cross(sub(focal, position), up));
    const double extent = std::sqrt(dot(frame.extent, frame.extent));
    const V3 panBy = scale(right, o.panFraction * extent);
    // In four phases, one a burst: zoom in, pan right, zoom out, pan back. zoom: fraction of the
    // distance; pan: fraction of panBy; each burst eases from where the last one ended.
    double zoom = 1, pan = 0, zoomFrom = 1, panFrom = 0, zoomTo = 1, panTo = 0;
    return burstPath(o.bursts, o.stepsPerBurst, o.stepMs, o.stillMs, [&](int b, int i) {
        if (i == 0) {
            const int phase = b % 4;
            zoomFrom = zoom;
            panFrom = pan;
            zoomTo = phase == 0 ? o.zoomFactor : phase == 2 ? 1.0 : zoom;
            panTo = phase == 1 ? 1.0 : phase == 3 ? 0.0 : pan;
        }
        const double u = ease(double(i + 1) / double(o.stepsPerBurst));
        zoom = zoomFrom + (zoomTo - zoomFrom) * u;
        pan = panFrom + (panTo - panFrom) * u;
        const V3 f = add(focal, scale(panBy, pan));
        const V3 p = add(f, scale(sub(position, focal), zoom));
        json camera = cameraJson(frame.camera, p, f);
        if (camera.value("parallelProjection", false) && camera.contains("parallelScale"))
            camera["parallelScale"] = camera["parallelScale"].get<double>() * zoom;
        return camera;
    });
}

} // namespace svr::client
