// Camera paths: strict parsing (each bad step named), the generators (bursts, still periods,
// the orbit about the volume centre), and every path shipped in client/paths/ loads.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "client/core/camera_path.h"
#include "core/error.h"

namespace svr::client {
namespace {

using nlohmann::json;

std::string errorOf(const json& j) {
    try {
        parseCameraPath(j, "p.json");
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

const json kCamera = {
    {"position", {100, -300, 80}}, {"focalPoint", {100, 100, 80}}, {"viewUp", {0, 0, 1}}};

TEST(CameraPath, ParsesTimedViews) {
    const json j =
        json::array({{{"timeMs", 0}, {"interaction", "start"}, {"view", {{"camera", kCamera}}}},
                     {{"timeMs", 16.5}, {"view", {{"camera", {{"position", {90, -300, 80}}}}}}},
                     {{"timeMs", 16.5}, {"interaction", "end"}},
                     {{"timeMs", 1500}}});
    const CameraPath p = parseCameraPath(j, "p.json");
    ASSERT_EQ(p.steps.size(), 4u);
    EXPECT_DOUBLE_EQ(p.durationMs(), 1500);
    EXPECT_EQ(p.viewCount(), 2u);
    EXPECT_EQ(p.steps[0].interaction, "start");
    EXPECT_TRUE(p.steps[1].view.has_value());
    EXPECT_FALSE(p.steps[2].view.has_value());
    EXPECT_EQ(p.steps[2].interaction, "end");
    EXPECT_EQ(parseCameraPath(cameraPathToJson(p), "again").steps.size(), 4u);
}

TEST(CameraPath, BadPathsAreOneLineErrorsNamingFileAndStep) {
    EXPECT_NE(errorOf(json::object()).find("p.json: a camera path must be a JSON array"),
              std::string::npos);
    EXPECT_NE(errorOf(json::array()).find("no steps"), std::string::npos);
    const json good = {{"timeMs", 0}, {"view", {{"camera", kCamera}}}};
    struct Case {
        json step;
        const char* says;
    } cases[] = {
        {{{"view", {{"method", "split"}}}}, "timeMs is missing"},
        {{{"timeMs", -1}}, "goes back in time"},
        {{{"timeMs", "soon"}}, "timeMs must be a number"},
        {{{"timeMs", 5}, {"view", {{"camera", {{"viewUp", {0, 0, 0}}}}}}}, "camera"},
        {{{"timeMs", 5}, {"view", {{"colour", 1}}}}, "colour"},
        {{{"timeMs", 5}, {"view", 3}}, "view must be an object"},
        {{{"timeMs", 5}, {"interaction", "pause"}}, "interaction must be"},
        {{{"timeMs", 5}, {"speed", 2}}, "unknown key 'speed'"},
    };
    for (const auto& c : cases) {
        const std::string e = errorOf(json::array({good, c.step}));
        EXPECT_NE(e.find("p.json: step 1"), std::string::npos) << e;
        EXPECT_NE(e.find(c.says), std::string::npos) << e;
        EXPECT_EQ(e.find('\n'), std::string::npos) << e;
    }
    EXPECT_NE(errorOf(json::array({{{"timeMs", 10}}, {{"timeMs", 5}}})).find("step 1: timeMs 5"),
              std::string::npos);
}

TEST(CameraPath, FilesNameThemselves) {
    const auto dir =
        std::filesystem::temp_directory_path() / ("svr-path-" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string bad = (dir / "bad.json").string(), good = (dir / "good.json").string();
    std::ofstream(bad) << "[{\"timeMs\": 0,";
    std::ofstream(good) << "[{\"timeMs\": 0, \"view\": {\"method\": \"linear\"}}]";
    EXPECT_EQ(loadCameraPath(good).steps.size(), 1u);
    try {
        loadCameraPath(bad);
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(std::string(e.what()).rfind(bad + ": not valid JSON", 0), 0u) << e.what();
    }
    EXPECT_THROW(loadCameraPath((dir / "missing.json").string()), Error);
    std::filesystem::remove_all(dir);
}

DatasetFrame frame() {
    const json description = {{"extent", {200, 200, 160}},
                              {"defaultView",
                               {{"camera",
                                 {{"position", {100, -400, 80}},
                                  {"focalPoint", {100, 100, 80}},
                                  {"viewUp", {0, 0, 1}},
                                  {"viewAngle", 30}}}}}};
    return datasetFrameFromDescription(description, "ct");
}

std::array<double, 3> position(const PathStep& s) {
    return s.view->at("camera").at("position").get<std::array<double, 3>>();
}

TEST(CameraPath, OrbitHasBurstsAndStillPeriods) {
    OrbitOptions o;
    o.bursts = 3;
    o.stepsPerBurst = 10;
    o.stepMs = 16;
    o.degreesPerBurst = 90;
    o.stillMs = 1000;
    const CameraPath p = orbitPath(frame(), o);
    EXPECT_EQ(p.viewCount(), 30u);
    int starts = 0, ends = 0;
    double lastEnd = -1;
    for (const auto& s : p.steps) {
        if (s.interaction == std::optional<std::string>("start")) {
            ++starts;
            if (lastEnd >= 0) {
                EXPECT_NEAR(s.timeMs - lastEnd, 1000, 1e-9); // the still period
            }
        }
        if (s.interaction == std::optional<std::string>("end")) {
            ++ends;
            lastEnd = s.timeMs;
        }
        if (!s.view) continue;
        const auto q = position(s); // on the circle of radius 500 about the centre, at z 80
        EXPECT_NEAR(std::hypot(q[0] - 100, q[1] - 100), 500, 1e-6);
        EXPECT_NEAR(q[2], 80, 1e-9);
    }
    EXPECT_EQ(starts, 3);
    EXPECT_EQ(ends, 3);
    EXPECT_NEAR(p.durationMs(), lastEnd + 1000, 1e-9);
    // A quarter turn per burst: the last view of the first burst looks from +x.
    const auto q = position(p.steps[9]);
    EXPECT_NEAR(q[0], 600, 1e-6);
    EXPECT_NEAR(q[1], 100, 1e-6);
    // What the generator writes, the parser takes.
    EXPECT_EQ(parseCameraPath(cameraPathToJson(p), "orbit").steps.size(), p.steps.size());
}

TEST(CameraPath, ZoomPanMovesAndComesBack) {
    ZoomPanOptions o;
    o.bursts = 4;
    o.stepsPerBurst = 8;
    const CameraPath p = zoomPanPath(frame(), o);
    EXPECT_EQ(p.viewCount(), 32u);
    double nearest = 1e9;
    for (const auto& s : p.steps)
        if (s.view) {
            const auto q = position(s);
            const auto f = s.view->at("camera").at("focalPoint").get<std::array<double, 3>>();
            nearest = std::min(nearest, std::hypot(q[0] - f[0], q[1] - f[1], q[2] - f[2]));
        }
    EXPECT_NEAR(nearest, 250, 1e-6); // zoomed to half the distance
    const PathStep* last = nullptr;
    for (const auto& s : p.steps)
        if (s.view) last = &s;
    const auto q = position(*last); // after zoom in, pan, zoom out, pan back: where it began
    EXPECT_NEAR(q[0], 100, 1e-6);
    EXPECT_NEAR(q[1], -400, 1e-6);
    EXPECT_EQ(parseCameraPath(cameraPathToJson(p), "zoom").steps.size(), p.steps.size());
}

TEST(CameraPath, GeneratorsCheckTheirInputs) {
    EXPECT_THROW(datasetFrameFromDescription(json{{"extent", {1, 2, 3}}}, "d"), Error);
    OrbitOptions o;
    o.bursts = 0;
    EXPECT_THROW(orbitPath(frame(), o), Error);
    ZoomPanOptions z;
    z.zoomFactor = 0;
    EXPECT_THROW(zoomPanPath(frame(), z), Error);
}

// Every path in the repository loads, has bursts and still periods.
TEST(CameraPath, ShippedPathsLoad) {
    const std::filesystem::path dir = std::filesystem::path(SVR_SOURCE_DIR) / "client" / "paths";
    int n = 0;
    if (std::filesystem::exists(dir))
        for (const auto& entry : std::filesystem::directory_iterator(dir)) {
            if (entry.path().extension() != ".json") continue;
            ++n;
            const CameraPath p = loadCameraPath(entry.path().string());
            EXPECT_GT(p.viewCount(), 10u) << entry.path();
            EXPECT_GT(p.durationMs(), 1000) << entry.path();
            int ends = 0;
            for (const auto& s : p.steps)
                ends += s.interaction == std::optional<std::string>("end");
            EXPECT_GE(ends, 2) << entry.path();
        }
    EXPECT_GE(n, 4) << "client/paths/ should hold the sample datasets' paths";
}

} // namespace
} // namespace svr::client
