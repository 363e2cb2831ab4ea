// The view JSON: a full example parses and round-trips; every kind of bad input is an
// svr::Error (SPEC §11); presets and ParaView colour maps are accepted.
#include <gtest/gtest.h>

#include "core/error.h"
#include "render/presets.h"
#include "render/view_json.h"

namespace svr {
namespace {

const char* kExample = R"({
  "camera": {"position": [100, -300, 80], "focalPoint": [100, 100, 80], "viewUp": [0, 0, 1],
             "viewAngle": 30, "parallelProjection": false, "parallelScale": 120},
  "clip": {"min": [0, 0, 0], "max": [200, 150, 160]},
  "transferFunction": {"points": [[-1000, 0, 0, 0, 0], [300, 1, 0.9, 0.8, 0.4]]},
  "labels": [{"value": 3, "rgba": [1, 0, 0, 1]}],
  "method": "linear",
  "blendMode": "maximum",
  "preintegration": true,
  "tolerance": 4,
  "size": [640, 480],
  "background": [0.1, 0.1, 0.2],
  "lighting": {"ambient": 0.3, "diffuse": 0.7, "specular": 0.2, "shininess": 40}
})";

TEST(ViewJson, FullExampleParsesAndRoundTrips) {
    View v = parseViewText(kExample, View{}, "example");
    EXPECT_EQ(v.method, Method::Linear);
    EXPECT_EQ(v.blend, BlendMode::Maximum);
    EXPECT_TRUE(v.preintegration);
    EXPECT_EQ(v.width, 640);
    EXPECT_EQ(v.height, 480);
    EXPECT_FLOAT_EQ(v.tolerance, 4.f);
    EXPECT_FLOAT_EQ(v.camera.position.y, -300.f);
    EXPECT_TRUE(v.clip);
    EXPECT_FLOAT_EQ(v.clipBox.hi.y, 150.f);
    ASSERT_EQ(v.transferFunction.colors.size(), 2u);
    EXPECT_FLOAT_EQ(v.transferFunction.opacities[1].a, 0.4f);
    ASSERT_EQ(v.transferFunction.labels.size(), 1u);
    EXPECT_FLOAT_EQ(v.background.b, 0.2f);
    EXPECT_FLOAT_EQ(v.background.a, 1.f);
    EXPECT_FLOAT_EQ(v.lighting.shininess, 40.f);
    View back = parseView(viewToJson(v), View{}, "round trip");
    EXPECT_EQ(viewToJson(back).dump(), viewToJson(v).dump());
}

TEST(ViewJson, AbsentFieldsKeepTheDefaults) {
    View defaults;
    defaults.width = 123;
    defaults.tolerance = 3.f;
    View v = parseViewText(R"({"method": "nearest"})", defaults, "partial");
    EXPECT_EQ(v.blend, BlendMode::Composite);
    EXPECT_EQ(v.width, 123);
    EXPECT_FLOAT_EQ(v.tolerance, 3.f);
    EXPECT_EQ(v.method, Method::Nearest);
}

TEST(ViewJson, PresetsAndParaViewMaps) {
    for (const std::string& name : presetNames()) {
        TransferFunctionSpec s = parseTransferFunction(nlohmann::json(name), "t");
        EXPECT_EQ(s.preset, name);
        EXPECT_EQ(parseTransferFunction(nlohmann::json{{"preset", name}}, "t").preset, name);
    }
    EXPECT_EQ(presetNames().size(), 7u);
    auto pv = nlohmann::json::parse(R"([{"Name": "Cool", "ColorSpace": "Diverging",
        "RGBPoints": [0, 0.2, 0.3, 0.8, 255, 0.7, 0.0, 0.1], "Points": [0, 0, 0.5, 0, 255, 0.5, 0.5, 0]}])");
    TransferFunctionSpec s = parseTransferFunction(pv, "paraview.json");
    ASSERT_EQ(s.colors.size(), 2u);
    EXPECT_FLOAT_EQ(s.colors[1].r, 0.7f);
    ASSERT_EQ(s.opacities.size(), 2u);
    EXPECT_FLOAT_EQ(s.opacities[1].a, 0.5f);
    EXPECT_THROW(parseTransferFunction(nlohmann::json("no-such-preset"), "t"), Error);
}

void expectRejected(const std::string& text) {
    EXPECT_THROW(parseViewText(text, View{}, "bad.json"), Error) << text;
}

TEST(ViewJson, BadInputIsAClearError) {
    expectRejected("{");
    expectRejected("[1, 2]");
    expectRejected(R"({"size": [18446744073709551616, 10]})"); // 2^64
    expectRejected(R"({"size": [-640, 480]})");
    expectRejected(R"({"size": [4097, 480]})");
    expectRejected(R"({"size": [640.5, 480]})");
    expectRejected(R"({"size": [640]})");
    expectRejected(R"({"tolerance": 1e999})");
    expectRejected(R"({"tolerance": -1})");
    expectRejected(R"({"tolerance": "8"})");
    expectRejected(R"({"camera": {"viewUp": [0, 0, 0]}})");
    expectRejected(R"({"camera": {"position": [0, 0, 5], "focalPoint": [0, 0, 0], "viewUp": [0, 0, 1]}})");
    expectRejected(R"({"camera": {"viewAngle": 0}})");
    expectRejected(R"({"camera": {"viewAngle": 180}})");
    expectRejected(R"({"camera": {"position": [0, 0]}})");
    expectRejected(R"({"camera": {"zoom": 2}})");
    expectRejected(R"({"method": "cubic"})");
    expectRejected(R"({"preintegration": 1})");
    expectRejected(R"({"preintegration": "yes"})");
    expectRejected(R"({"methd": "split"})");
    expectRejected(R"({"background": [2, 0, 0]})");
    expectRejected(R"({"lighting": {"ambient": -1}})");
    expectRejected(R"({"clip": {"min": [0, 0, 0], "max": [0, 10, 10]}})");
    expectRejected(R"({"labels": [{"value": 70000, "rgba": [1, 1, 1, 1]}]})");
    expectRejected(R"({"transferFunction": {"points": [[0, 1, 1, 1]]}})");
    expectRejected(R"({"transferFunction": {"points": [[0, 1, 1, 1, 1.5]]}})");
    expectRejected(R"({"transferFunction": {"RGBPoints": [0, 1, 1]}})");
    expectRejected(R"({"transferFunction": 42})");
    std::string big = R"({"transferFunction": {"points": [)";
    for (int i = 0; i < 4097; ++i) big += std::string(i ? "," : "") + "[" + std::to_string(i) + ",1,1,1,0.5]";
    expectRejected(big + "]}}");
}

TEST(ViewJson, ExtraKeysAreAllowedOnlyWhenNamed) {
    const char* text = R"({"format": "jpeg", "quality": 80})";
    EXPECT_THROW(parseViewText(text, View{}, "m"), Error);
    EXPECT_NO_THROW(parseViewText(text, View{}, "m", {"format", "quality"}));
}

} // namespace
} // namespace svr
