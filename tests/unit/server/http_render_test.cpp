// POST /api/v1/render on the real svr-server: decodable images of the requested size, PNGs
// equal to svr-render's for the same dataset and view, and the bad-input table (each case its
// status, and the server still serving a good request after it).
#include "server_fixture.h"

#include <cstdio>

#include <nlohmann/json.hpp>
#include <turbojpeg.h>

#include "image/image.h"

namespace svr::test {
namespace {

using nlohmann::json;

const char* kGood = R"({"dataset": "ct", "size": [32, 24], "tolerance": 4})";

struct JpegInfo {
    int width = 0, height = 0;
    bool decoded = false;
};

JpegInfo decodeJpeg(const std::string& bytes) {
    JpegInfo info;
    tjhandle h = tjInitDecompress();
    int subsampling = 0, colorspace = 0;
    auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
    if (tjDecompressHeader3(h, data, (unsigned long)bytes.size(), &info.width, &info.height,
                            &subsampling, &colorspace) == 0) {
        std::vector<unsigned char> rgb(std::size_t(info.width) * info.height * 3);
        info.decoded = tjDecompress2(h, data, (unsigned long)bytes.size(), rgb.data(), info.width,
                                     0, info.height, TJPF_RGB, 0) == 0;
    }
    tjDestroy(h);
    return info;
}

Image8 decodePngBody(const HttpResponse& r) {
    return decodePng(reinterpret_cast<const std::uint8_t*>(r.body().data()), r.body().size(),
                     "response");
}

TEST(HttpRender, PngOfTheRequestedSizeWithStats) {
    ServerProcess server;
    HttpResponse r =
        httpPost(server.port(), "/api/v1/render", R"({"dataset": "ct", "size": [64, 48]})");
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(r[http::field::content_type], "image/png"); // PNG unless asked otherwise
    Image8 image = decodePngBody(r);
    EXPECT_EQ(image.width, 64);
    EXPECT_EQ(image.height, 48);
    json stats = json::parse(std::string(r["X-Svr-Stats"]));
    EXPECT_TRUE(stats["final"].get<bool>());
    EXPECT_FALSE(stats["cancelled"].get<bool>());
    EXPECT_GE(stats["renderMs"].get<double>(), 0.0);
    EXPECT_TRUE(stats.contains("levelHistogram"));
}

TEST(HttpRender, JpegOfTheRequestedSize) {
    ServerProcess server;
    for (const char* body :
         {R"({"dataset": "ct", "size": [64, 48], "format": "jpeg"})",
          R"({"dataset": "ct", "size": [33, 17], "format": "jpeg", "quality": 50})",
          R"({"dataset": "labels", "size": [1, 1], "format": "jpg", "quality": 100})"}) {
        HttpResponse r = httpPost(server.port(), "/api/v1/render", body);
        ASSERT_EQ(r.result_int(), 200u) << body << ": " << r.body();
        EXPECT_EQ(r[http::field::content_type], "image/jpeg");
        JpegInfo info = decodeJpeg(r.body());
        EXPECT_TRUE(info.decoded) << body;
        json request = json::parse(body);
        EXPECT_EQ(info.width, request["size"][0].get<int>()) << body;
        EXPECT_EQ(info.height, request["size"][1].get<int>()) << body;
    }
}

// The same dataset and view through svr-render: the pixels must be the same, bit for bit.
TEST(HttpRender, PngMatchesSvrRender) {
    ServerProcess server;
    TempDir work("server-render");
    const json views[] = {
        {{"size", {40, 30}}},
        {{"size", {50, 37}},
         {"method", "linear"},
         {"tolerance", 1},
         {"camera",
          {{"position", {24, -90, 40}},
           {"focalPoint", {24, 20, 16}},
           {"viewUp", {0, 0, 1}},
           {"viewAngle", 35}}},
         {"transferFunction", {{"points", {{-1000, 0, 0, 0, 0}, {300, 1, 0.9, 0.8, 0.5}}}}},
         {"background", {0.1, 0.2, 0.3}}},
        {{"size", {31, 29}},
         {"method", "nearest"},
         {"tolerance", 0},
         {"clip", {{"min", {0, 0, 0}}, {"max", {30, 40, 20}}}}},
        {{"size", {36, 28}}, {"method", "split"}, {"tolerance", 2}, {"blendMode", "maximum"}},
    };
    int i = 0;
    for (const char* dataset : {"ct", "labels"}) {
        for (const json& view : views) {
            const std::string viewFile = work.file("view" + std::to_string(i) + ".json");
            const std::string outFile = work.file("out" + std::to_string(i++) + ".png");
            writeText(viewFile, view.dump());
            json request = view;
            request["dataset"] = dataset;
            HttpResponse r = httpPost(server.port(), "/api/v1/render", request.dump());
            ASSERT_EQ(r.result_int(), 200u) << r.body();
            Process tool({kRenderBinary, testDataDir() + "/" + dataset, "--view", viewFile, "-o",
                          outFile, "--backend", "cpu"},
                         {}, work.file("render-stderr.txt"));
            ASSERT_EQ(tool.waitExit(60s), 0) << readText(work.file("render-stderr.txt"));
            Image8 served = decodePngBody(r), rendered = readPng(outFile);
            ASSERT_EQ(served.width, rendered.width);
            ASSERT_EQ(served.height, rendered.height);
            EXPECT_TRUE(served.rgba == rendered.rgba) << dataset << " " << view.dump();
        }
    }
}

// Every bad request gets its status and a JSON error, and the next good one is served.
TEST(HttpRender, BadInputTable) {
    ServerProcess server;
    const unsigned short port = server.port();
    struct Case {
        const char* what;
        std::string body;
        unsigned status;
    };
    const std::vector<Case> cases = {
        {"malformed JSON", R"({"dataset": "ct", "size": [32, 24])", 400},
        {"empty body", "", 400},
        {"not an object", R"([1, 2, 3])", 400},
        {"NaN", R"({"dataset": "ct", "tolerance": NaN})", 400},
        {"1e999", R"({"dataset": "ct", "tolerance": 1e999})", 400},
        {"-1e999 in the camera", R"({"dataset": "ct", "camera": {"position": [-1e999, 0, 0]}})",
         400},
        {"2^64 width", R"({"dataset": "ct", "size": [18446744073709551616, 24]})", 400},
        {"2^64-1 width", R"({"dataset": "ct", "size": [18446744073709551615, 24]})", 400},
        {"2^64-1 quality",
         R"({"dataset": "ct", "format": "jpeg", "quality": 18446744073709551615})", 400},
        {"quality 0", R"({"dataset": "ct", "format": "jpeg", "quality": 0})", 400},
        {"quality 80.5", R"({"dataset": "ct", "format": "jpeg", "quality": 80.5})", 400},
        {"format gif", R"({"dataset": "ct", "format": "gif"})", 400},
        {"negative size", R"({"dataset": "ct", "size": [-32, 24]})", 400},
        {"zero size", R"({"dataset": "ct", "size": [0, 24]})", 400},
        {"float size", R"({"dataset": "ct", "size": [32.5, 24]})", 400},
        {"100000 x 100000", R"({"dataset": "ct", "size": [100000, 100000]})", 400},
        {"4097 wide", R"({"dataset": "ct", "size": [4097, 10]})", 400},
        {"zero view-up", R"({"dataset": "ct", "camera": {"viewUp": [0, 0, 0]}})", 400},
        {"parallel view-up",
         R"({"dataset": "ct", "camera": {"position": [0, 0, 100], "focalPoint": [0, 0, 0], "viewUp": [0, 0, 1]}})",
         400},
        {"eye at the focal point",
         R"({"dataset": "ct", "camera": {"position": [1, 2, 3], "focalPoint": [1, 2, 3]}})", 400},
        {"fov 0", R"({"dataset": "ct", "camera": {"viewAngle": 0}})", 400},
        {"fov 180", R"({"dataset": "ct", "camera": {"viewAngle": 180}})", 400},
        {"negative tolerance", R"({"dataset": "ct", "tolerance": -1})", 400},
        {"unknown key", R"({"dataset": "ct", "colour": "red"})", 400},
        {"unknown method", R"({"dataset": "ct", "method": "cubic"})", 400},
        {"unknown blend mode", R"({"dataset": "ct", "blendMode": "max"})", 400},
        {"blend mode not a string", R"({"dataset": "ct", "blendMode": 1})", 400},
        {"unknown preset", R"({"dataset": "ct", "transferFunction": "rainbow"})", 400},
        {"inverted clip", R"({"dataset": "ct", "clip": {"min": [10, 0, 0], "max": [0, 10, 10]}})",
         400},
        {"no dataset", R"({"size": [32, 24]})", 400},
        {"dataset not a string", R"({"dataset": 7})", 400},
        {"unknown dataset", R"({"dataset": "nosuch"})", 404},
        {"../x", R"({"dataset": "../x"})", 400},
        {"..", R"({"dataset": ".."})", 400},
        {"absolute path", R"({"dataset": "/etc"})", 400},
        {"deep nesting", std::string(100000, '[') + std::string(100000, ']'), 400},
    };
    for (const Case& c : cases) {
        HttpResponse r = httpPost(port, "/api/v1/render", c.body);
        EXPECT_EQ(r.result_int(), c.status) << c.what << ": " << r.body();
        EXPECT_EQ(r[http::field::content_type], "application/json") << c.what;
        json error = json::parse(r.body(), nullptr, false);
        EXPECT_TRUE(error.is_object() && error["error"].is_string()) << c.what << ": " << r.body();
        HttpResponse good = httpPost(port, "/api/v1/render", kGood);
        EXPECT_EQ(good.result_int(), 200u) << "after " << c.what << ": " << good.body();
    }
    // Over the body limit: 413, and still serving.
    HttpResponse big = httpPost(port, "/api/v1/render", std::string((1 << 20) + 1, ' '));
    EXPECT_EQ(big.result_int(), 413u);
    EXPECT_EQ(httpPost(port, "/api/v1/render", kGood).result_int(), 200u);
}

TEST(HttpRender, MaxImageSideOption) {
    ServerProcess server({"--max-image-side", "64"});
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "ct", "size": [65, 10]})")
                  .result_int(),
              400u);
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "ct", "size": [64, 64]})")
                  .result_int(),
              200u);
}

TEST(HttpRender, TokenAndRender) {
    ServerProcess server({"--token", "t0ken"});
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", kGood, "t0ken").result_int(), 200u);
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", kGood, "t0kem").result_int(), 401u);
}

TEST(HttpRender, RendersCountInTheMetrics) {
    ServerProcess server;
    ASSERT_EQ(httpPost(server.port(), "/api/v1/render", kGood).result_int(), 200u);
    ASSERT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": 1})").result_int(), 400u);
    ASSERT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "../x"})").result_int(),
              400u);
    ASSERT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "no"})").result_int(), 404u);
    const std::string metrics = httpGet(server.port(), "/metrics").body();
    EXPECT_NE(metrics.find("svr_frames_total{kind=\"http\"} 1"), std::string::npos) << metrics;
    EXPECT_NE(metrics.find("svr_http_requests_total{code=\"400\"} 2"), std::string::npos)
        << metrics;
    EXPECT_NE(metrics.find("svr_errors_total{kind=\"bad_request\"} 2"), std::string::npos)
        << metrics;
    EXPECT_NE(metrics.find("svr_errors_total{kind=\"not_found\"} 1"), std::string::npos) << metrics;
}

} // namespace
} // namespace svr::test
