// The window's view state and its keys: each change is the stream message the server takes
// (docs/PROTOCOL.md), and the hello carries all of it for a reconnection.
#include <gtest/gtest.h>

#include "client/viewer/layout.h"
#include "client/viewer/viewer_state.h"

namespace svr::client {
namespace {

using nlohmann::json;

json ready() {
    return json::parse(R"({"type": "ready", "session": 1, "dataset": "ct",
        "volume": {"dims": [48, 40, 32], "spacing": [1, 1, 2], "kind": "scalar"},
        "view": {"camera": {"position": [24, -100, 32], "focalPoint": [24, 20, 32], "viewUp": [0, 0, 1],
                            "viewAngle": 30, "parallelProjection": false, "parallelScale": 40},
                 "method": "split", "size": [320, 240]},
        "settings": {"tauInteractive": 8, "tauMin": 1, "tauMax": 64, "adaptive": true},
        "limits": {"maxImageSide": 1000, "maxMessageBytes": 1048576}})");
}

json description() {
    return json::parse(
        R"({"name": "ct", "extent": [48, 40, 64], "directions": [[1,0,0],[0,1,0],[0,0,1]],
        "presets": ["ct-bone", "ct-soft-tissue"],
        "defaultView": {"camera": {"position": [1, 2, 300], "focalPoint": [24, 20, 32], "viewUp": [0, 1, 0]}}})");
}

TEST(ViewerState, TheFirstHelloLeavesTheViewToTheServer) {
    ViewerState s("ct", "", "", "png");
    s.setViewport({320, 240});
    const json hello = s.hello();
    EXPECT_EQ(hello["dataset"], "ct");
    EXPECT_EQ(hello["view"]["size"], json({320, 240}));
    EXPECT_FALSE(hello["view"].contains("camera"));
    EXPECT_FALSE(hello["view"].contains("method"));
    EXPECT_FALSE(hello.contains("token"));
    EXPECT_EQ(hello["settings"], json({{"stillFormat", "png"}}));
}

TEST(ViewerState, AReconnectionsHelloCarriesTheWholeState) {
    ViewerState s("ct", "s3cret", "", "jpeg");
    s.onReady(ready());
    s.setDescription(description());
    std::string note;
    s.cycleMethod();
    s.scaleTau(0.5);
    ASSERT_TRUE(s.preset(1, note));
    const json hello = s.hello();
    EXPECT_EQ(hello["token"], "s3cret");
    EXPECT_EQ(hello["view"]["camera"]["position"], json({24, -100, 32}));
    EXPECT_EQ(hello["view"]["method"], "nearest");
    EXPECT_EQ(hello["view"]["transferFunction"], "ct-soft-tissue");
    EXPECT_EQ(hello["settings"]["tauInteractive"], 4);
    EXPECT_EQ(hello["settings"]["adaptive"], false);
}

TEST(ViewerState, KeysGiveTheMessagesTheServerTakes) {
    ViewerState s("ct", "", "", "jpeg");
    s.onReady(ready());
    EXPECT_EQ(s.cycleMethod(), json({{"type", "method"}, {"method", "nearest"}}));
    EXPECT_EQ(s.cycleMethod()["method"], "linear");
    EXPECT_EQ(s.cycleMethod()["method"], "split");
    EXPECT_EQ(s.scaleTau(2.0),
              json({{"type", "settings"},
                    {"settings", {{"tauInteractive", 16.0}, {"adaptive", false}}}}));
    for (int i = 0; i < 10; ++i)
        s.scaleTau(2.0);
    EXPECT_EQ(s.tauInteractive(), 64); // the server's tauMax
    for (int i = 0; i < 10; ++i)
        s.scaleTau(0.5);
    EXPECT_EQ(s.tauInteractive(), 1);
    EXPECT_EQ(s.toggleAdaptive()["settings"]["adaptive"], true);
    EXPECT_FALSE(s.hello()["view"].contains("preintegration")); // the server's until toggled
    EXPECT_EQ(s.togglePreintegration(), json({{"type", "view"}, {"view", {{"preintegration", true}}}}));
    EXPECT_EQ(s.hello()["view"]["preintegration"], true); // a reconnection keeps it
    std::string note;
    EXPECT_EQ((*s.key('e', false, note))["view"]["preintegration"], false);
    EXPECT_EQ(note, "pre-integration off");
}

TEST(ViewerState, PresetsAndViewsNeedTheDescription) {
    ViewerState s("ct", "", "", "jpeg");
    s.onReady(ready());
    std::string note;
    EXPECT_FALSE(s.preset(0, note));
    EXPECT_NE(note.find("not known yet"), std::string::npos);
    EXPECT_FALSE(s.anatomical('A', note));
    // Reset works from the ready's camera until the description says the default view.
    auto reset = s.resetCamera(note);
    ASSERT_TRUE(reset);
    EXPECT_EQ((*reset)["camera"]["position"], json({24, -100, 32}));
    s.setDescription(description());
    auto tf = s.preset(0, note);
    ASSERT_TRUE(tf);
    EXPECT_EQ(*tf, json({{"type", "transferFunction"}, {"transferFunction", "ct-bone"}}));
    EXPECT_FALSE(s.preset(4, note));
    EXPECT_EQ(note, "preset 5: ct has 2 presets");
    reset = s.resetCamera(note);
    ASSERT_TRUE(reset);
    EXPECT_EQ((*reset)["camera"]["position"], json({1, 2, 300}));
    auto a = s.anatomical('A', note);
    ASSERT_TRUE(a);
    EXPECT_EQ((*a)["camera"]["focalPoint"], json({24, 20, 32}));
    EXPECT_EQ((*a)["camera"]["viewUp"], json({0, 0, 1}));
    EXPECT_NEAR(s.minDistance(), 0.01 * std::sqrt(48 * 48 + 40 * 40 + 64 * 64), 1e-9);
}

TEST(ViewerState, TheViewportIsSentWhenItChangesAndFitsTheServersLimit) {
    ViewerState s("ct", "", "", "jpeg");
    s.onReady(ready()); // maxImageSide 1000
    auto m = s.setViewport({800, 600});
    ASSERT_TRUE(m);
    EXPECT_EQ(*m, json({{"type", "viewport"}, {"width", 800}, {"height", 600}}));
    EXPECT_FALSE(s.setViewport({800, 600}));
    m = s.setViewport({2000, 1000}); // HiDPI: pixels, clamped with the aspect kept
    ASSERT_TRUE(m);
    EXPECT_EQ((*m)["width"], 1000);
    EXPECT_EQ((*m)["height"], 500);
}

TEST(Layout, LetterboxKeepsTheAspectAndCentres) {
    const Rect same = letterbox({640, 480}, {640, 480});
    EXPECT_EQ(same.x, 0);
    EXPECT_EQ(same.width, 640);
    EXPECT_EQ(same.height, 480);
    const Rect wide = letterbox({400, 200}, {400, 400}); // bars above and below
    EXPECT_EQ(wide.width, 400);
    EXPECT_EQ(wide.height, 200);
    EXPECT_EQ(wide.y, 100);
    const Rect tall = letterbox({160, 120}, {800, 300}); // scaled up, bars left and right
    EXPECT_EQ(tall.height, 300);
    EXPECT_EQ(tall.width, 400);
    EXPECT_EQ(tall.x, 200);
    EXPECT_EQ(letterbox({0, 0}, {10, 10}).width, 0);
}

} // namespace
} // namespace svr::client

namespace svr::client {
namespace {

TEST(ViewerState, TheKeysOfTheWindow) {
    ViewerState s("ct", "", "", "jpeg");
    s.onReady(ready());
    s.setDescription(description());
    std::string note;
    EXPECT_EQ((*s.key('m', false, note))["type"], "method");
    EXPECT_EQ(note, "method nearest");
    EXPECT_EQ((*s.key('[', false, note))["settings"]["tauInteractive"], 4);
    EXPECT_EQ(note, "interactive tau 4 (adaptive off)");
    EXPECT_EQ((*s.key(']', false, note))["settings"]["tauInteractive"], 8);
    EXPECT_EQ((*s.key('t', false, note))["settings"]["adaptive"], true);
    EXPECT_EQ((*s.key('2', false, note))["transferFunction"], "ct-soft-tissue");
    EXPECT_EQ((*s.key('r', false, note))["camera"]["position"], json({1, 2, 300}));
    const json right = *s.key('r', true, note); // shift+r: from the patient's right (-x in LPS)
    EXPECT_LT(right["camera"]["position"][0].get<double>(), 24);
    EXPECT_EQ(note, "view from R");
    const json superior = *s.key('s', false, note);
    EXPECT_GT(superior["camera"]["position"][2].get<double>(), 32);
    EXPECT_FALSE(s.key('z', false, note));
}

} // namespace
} // namespace svr::client
