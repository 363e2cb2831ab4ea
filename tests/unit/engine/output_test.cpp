// Caller-owned output: RGBA into the caller's buffer, and YCbCr 4:2:0 planes that equal the
// conversion of the RGBA frame (JPEG from planes: tests/unit/image).
#include <cmath>

#include "engine_test_util.h"
#include "render/yuv.h"

namespace svr::test {
namespace {

PhantomDataset& dataset() {
    static PhantomDataset d{"phantom:ct:80x72x60"};
    return d;
}

struct Planes {
    std::vector<std::uint8_t> y, cb, cr;
    Planes(int w, int h) : y(lumaBytes(w, h)), cb(chromaBytes(w, h)), cr(chromaBytes(w, h)) {}
    YuvPlanes view(int w, int h) { return YuvPlanes{y.data(), cb.data(), cr.data(), w, h}; }
};

Planes convert(const std::vector<std::uint8_t>& rgba, int w, int h) {
    Planes p(w, h);
    YuvPlanes out = p.view(w, h);
    for (int by = 0; by < (h + 1) / 2; ++by)
        for (int bx = 0; bx < (w + 1) / 2; ++bx) rgbaBlockToYuv420(rgba.data(), out, bx, by);
    return p;
}

TEST(Yuv420, MatchesTheJfifFormulasWithinRounding) {
    const int w = 5, h = 3; // odd on both axes: the edge repeats
    std::vector<std::uint8_t> rgba(std::size_t(w) * h * 4);
    for (std::size_t i = 0; i < rgba.size(); ++i) rgba[i] = std::uint8_t((i * 97 + 13) % 256);
    Planes p = convert(rgba, w, h);
    auto px = [&](int x, int y, int c) {
        x = std::min(x, w - 1);
        y = std::min(y, h - 1);
        return double(rgba[(std::size_t(y) * w + x) * 4 + c]);
    };
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            double want = 0.299 * px(x, y, 0) + 0.587 * px(x, y, 1) + 0.114 * px(x, y, 2);
            EXPECT_LE(std::fabs(p.y[std::size_t(y) * w + x] - want), 0.51) << x << "," << y;
        }
    for (int by = 0; by < (h + 1) / 2; ++by)
        for (int bx = 0; bx < (w + 1) / 2; ++bx) {
            double r = 0, g = 0, b = 0;
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx) {
                    r += px(2 * bx + dx, 2 * by + dy, 0) / 4;
                    g += px(2 * bx + dx, 2 * by + dy, 1) / 4;
                    b += px(2 * bx + dx, 2 * by + dy, 2) / 4;
                }
            const std::size_t c = std::size_t(by) * ((w + 1) / 2) + bx;
            EXPECT_LE(std::fabs(p.cb[c] - (-0.168736 * r - 0.331264 * g + 0.5 * b + 128)), 0.51);
            EXPECT_LE(std::fabs(p.cr[c] - (0.5 * r - 0.418688 * g - 0.081312 * b + 128)), 0.51);
        }
}

TEST(Output, PlanesEqualTheConversionOfTheRgbaFrame) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = dataset().store();
    for (auto [w, h] : {std::pair{96, 72}, std::pair{101, 57}}) {
        const View view = engineView(store.volume(), 1, w, h);
        const RenderResult rgba = renderer->render(store, view);
        HostBuffer buffer = renderer->allocateHost(lumaBytes(w, h) + 2 * chromaBytes(w, h));
        FrameOutput out;
        out.format = PixelFormat::Yuv420;
        out.planes[0] = buffer.data();
        out.planes[1] = out.planes[0] + lumaBytes(w, h);
        out.planes[2] = out.planes[1] + chromaBytes(w, h);
        auto context = renderer->makeContext();
        RenderStats stats = renderer->render(*context, store, view, {}, out);
        EXPECT_TRUE(stats.final);
        Planes want = convert(rgba.image.rgba, w, h);
        EXPECT_TRUE(std::equal(want.y.begin(), want.y.end(), out.planes[0])) << w << "x" << h;
        EXPECT_TRUE(std::equal(want.cb.begin(), want.cb.end(), out.planes[1])) << w << "x" << h;
        EXPECT_TRUE(std::equal(want.cr.begin(), want.cr.end(), out.planes[2])) << w << "x" << h;
    }
}

TEST(Output, AnOutputWithoutItsBuffersIsAnError) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = dataset().store();
    auto context = renderer->makeContext();
    FrameOutput none;
    EXPECT_THROW(renderer->render(*context, store, engineView(store.volume(), 0), {}, none), Error);
    FrameOutput planes;
    planes.format = PixelFormat::Yuv420;
    EXPECT_THROW(renderer->render(*context, store, engineView(store.volume(), 0), {}, planes), Error);
}

} // namespace
} // namespace svr::test
