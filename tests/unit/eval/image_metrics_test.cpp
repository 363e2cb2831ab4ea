// PSNR, SSIM, mean CIEDE2000 and silhouette error on small synthetic images with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/error.h"
#include "eval/colour.h"
#include "eval/image_metrics.h"

namespace svr::eval {
namespace {

struct TestImage {
    int w, h;
    std::vector<std::uint8_t> rgba;
    std::vector<float> rgbaF;
    TestImage(int width, int height, std::uint8_t grey = 0)
        : w(width), h(height), rgba(std::size_t(width) * height * 4, grey),
          rgbaF(std::size_t(width) * height * 4, 0.f) {
        for (std::size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;
    }
    void set(int x, int y, std::uint8_t r, std::uint8_t g, std::uint8_t b, float alpha) {
        std::size_t i = (std::size_t(y) * w + x) * 4;
        rgba[i] = r;
        rgba[i + 1] = g;
        rgba[i + 2] = b;
        rgbaF[i] = alpha * r / 255.f;
        rgbaF[i + 1] = alpha * g / 255.f;
        rgbaF[i + 2] = alpha * b / 255.f;
        rgbaF[i + 3] = alpha;
    }
};

TEST(Psnr, KnownMse) {
    TestImage a(16, 16, 100), b(16, 16, 110); // MSE 100 on every channel
    EXPECT_NEAR(psnr(a.rgba.data(), b.rgba.data(), 16, 16), 10.0 * std::log10(255.0 * 255.0 / 100.0),
                1e-9);
    EXPECT_EQ(psnr(a.rgba.data(), a.rgba.data(), 16, 16), kMaxPsnr);
    // Alpha is ignored.
    TestImage c = a;
    c.rgba[3] = 0;
    EXPECT_EQ(psnr(a.rgba.data(), c.rgba.data(), 16, 16), kMaxPsnr);
}

TEST(Ssim, IdenticalIsOneAndConstantImagesMatchTheFormula) {
    std::mt19937 rng(3);
    TestImage a(32, 24);
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (i % 4 != 3) a.rgba[i] = std::uint8_t(rng() % 256);
    EXPECT_NEAR(ssim(a.rgba.data(), a.rgba.data(), 32, 24), 1.0, 1e-12);
    // Two constant images: variances are zero, SSIM = (2 mx my + C1) / (mx^2 + my^2 + C1).
    TestImage x(20, 20, 100), y(20, 20, 140);
    const double c1 = (0.01 * 255) * (0.01 * 255);
    double expected = (2.0 * 100 * 140 + c1) / (100.0 * 100 + 140.0 * 140 + c1);
    EXPECT_NEAR(ssim(x.rgba.data(), y.rgba.data(), 20, 20), expected, 1e-9);
}

TEST(Ssim, FallsWithNoiseAndIsSymmetric) {
    std::mt19937 rng(5);
    TestImage a(40, 40);
    for (int y = 0; y < 40; ++y)
        for (int x = 0; x < 40; ++x) {
            std::uint8_t v = std::uint8_t((x * 6 + y * 3) % 256);
            a.set(x, y, v, v, v, 1.f);
        }
    double last = 1.0;
    for (int amplitude : {4, 16, 64}) {
        TestImage b = a;
        for (std::size_t i = 0; i < b.rgba.size(); ++i)
            if (i % 4 != 3)
                b.rgba[i] = std::uint8_t(std::clamp(int(b.rgba[i]) + int(rng() % (2 * amplitude + 1)) - amplitude, 0, 255));
        double s = ssim(a.rgba.data(), b.rgba.data(), 40, 40);
        EXPECT_LT(s, last) << amplitude;
        EXPECT_NEAR(s, ssim(b.rgba.data(), a.rgba.data(), 40, 40), 1e-12);
        last = s;
    }
    EXPECT_THROW(ssim(a.rgba.data(), a.rgba.data(), 10, 40), Error);
}

TEST(MeanCiede2000, AveragesOverTheFootprintOnly) {
    TestImage a(8, 8), b(8, 8);
    // Two footprint pixels: one identical, one red against green; the rest is background.
    a.set(1, 1, 200, 50, 50, 1.f);
    b.set(1, 1, 200, 50, 50, 1.f);
    a.set(2, 2, 255, 0, 0, 1.f);
    b.set(2, 2, 0, 255, 0, 0.5f);
    std::int64_t footprint = 0;
    double d = meanCiede2000(a.rgba.data(), b.rgba.data(), a.rgbaF.data(), b.rgbaF.data(), 8, 8,
                             &footprint);
    EXPECT_EQ(footprint, 2);
    double redGreen = ciede2000(srgbToLab(1, 0, 0), srgbToLab(0, 1, 0));
    EXPECT_NEAR(d, redGreen / 2.0, 1e-9);
    TestImage empty(8, 8);
    EXPECT_EQ(meanCiede2000(empty.rgba.data(), empty.rgba.data(), empty.rgbaF.data(),
                            empty.rgbaF.data(), 8, 8, &footprint), 0.0);
    EXPECT_EQ(footprint, 0);
}

TEST(SilhouetteError, XorOverReferenceArea) {
    TestImage ref(10, 10), test(10, 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 4; ++x) ref.set(x, y, 255, 255, 255, 0.9f); // 40 pixels
    for (int y = 0; y < 10; ++y)
        for (int x = 1; x < 5; ++x) test.set(x, y, 255, 255, 255, 0.9f); // shifted by one
    EXPECT_NEAR(silhouetteError(test.rgbaF.data(), ref.rgbaF.data(), 10, 10), 20.0 / 40.0, 1e-12);
    EXPECT_EQ(silhouetteError(ref.rgbaF.data(), ref.rgbaF.data(), 10, 10), 0.0);
    // Alpha exactly at the threshold is outside; below-threshold haze does not count.
    TestImage haze(10, 10);
    for (int y = 0; y < 10; ++y)
        for (int x = 0; x < 10; ++x) haze.set(x, y, 255, 255, 255, 0.5f);
    TestImage none(10, 10);
    EXPECT_EQ(silhouetteError(haze.rgbaF.data(), none.rgbaF.data(), 10, 10), 0.0);
    // An empty reference: the count of wrong pixels.
    EXPECT_EQ(silhouetteError(ref.rgbaF.data(), none.rgbaF.data(), 10, 10), 40.0);
}

} // namespace
} // namespace svr::eval
