// Camera paths: a JSON array of timed views that svr-loadtest and svr-client --headless replay,
// and the generator of the paths shipped in client/paths/.
//
//   [{"timeMs": 0,    "interaction": "start", "view": {"camera": {...}}},
//    {"timeMs": 16,   "view": {"camera": {"position": [...]}}},
//    {"timeMs": 960,  "interaction": "end"},
//    {"timeMs": 2160, "view": {...}}, ...]
//
// `view` is a partial view JSON (docs/PROTOCOL.md, "View") over the session's current view;
// `interaction` is "start" or "end", sent as an interaction message ("start" before the
// step's view, "end" after it).
// Times are milliseconds from the start of the replay, finite and non-decreasing. A step with
// neither view nor interaction only marks time (the end of the last still period): the path
// lasts until its last step.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace svr::client {

struct PathStep {
    double timeMs = 0;
    std::optional<nlohmann::json> view;     // partial view JSON
    std::optional<std::string> interaction; // "start" or "end"
};

struct CameraPath {
    std::vector<PathStep> steps;
    double durationMs() const { return steps.empty() ? 0.0 : steps.back().timeMs; }
    // The number of steps that carry a view (the inputs a replay sends).
    std::size_t viewCount() const;
};

// Strict: every view is checked with svr::parseView over a default View, so a bad path fails
// here with one svr::Error line naming `what` (the file) and the step ("path.json: step 3:
// camera viewUp must be a non-zero vector").
CameraPath parseCameraPath(const nlohmann::json& j, const std::string& what);
CameraPath loadCameraPath(const std::string& file);
nlohmann::json cameraPathToJson(const CameraPath& path);

// What the generators need of a dataset: its extent in mm and the camera of its default view
// (both in GET /api/v1/datasets/{name}: "extent", "defaultView").
struct DatasetFrame {
    std::array<double, 3> extent{1, 1, 1};
    nlohmann::json camera; // {"position", "focalPoint", "viewUp", ...}
};
// From a dataset description (the JSON of GET /api/v1/datasets/{name}); svr::Error naming
// `what` when extent or defaultView.camera is missing.
DatasetFrame datasetFrameFromDescription(const nlohmann::json& description,
                                         const std::string& what);

// Bursts of interaction separated by still periods: each burst is "start", `stepsPerBurst`
// camera steps `stepMs` apart orbiting `degreesPerBurst` about the volume centre's vertical
// axis (the default camera's viewUp), then "end", then `stillMs` without input.
struct OrbitOptions {
    int bursts = 4;
    int stepsPerBurst = 60;
    double stepMs = 16;
    double degreesPerBurst = 45;
    double stillMs = 1200;
};
CameraPath orbitPath(const DatasetFrame& frame, const OrbitOptions& options = {});

// Bursts that alternately zoom (dolly towards the focal point, to `zoomFactor` of the
// distance, and back) and pan (focal point and camera moved together sideways by
// `panFraction` of the extent and back), with still periods between.
struct ZoomPanOptions {
    int bursts = 4;
    int stepsPerBurst = 60;
    double stepMs = 16;
    double zoomFactor = 0.5;
    double panFraction = 0.25;
    double stillMs = 1200;
};
CameraPath zoomPanPath(const DatasetFrame& frame, const ZoomPanOptions& options = {});

} // namespace svr::client
