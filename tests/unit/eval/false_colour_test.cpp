// The colour cone and the false-colour count: composites of the cone's colours and white are
// inside; colours no mix produces are outside, at the CIEDE2000 distance of their projection.
#include <gtest/gtest.h>

#include <random>

#include "core/error.h"
#include "eval/false_colour.h"

namespace svr::eval {
namespace {

const Rgb kRed{0.9f, 0.1f, 0.1f}, kBlue{0.1f, 0.2f, 0.9f}, kGreen{0.1f, 0.8f, 0.2f};

TEST(ColourCone, CompositesOfItsColoursAreInside) {
    ColourCone cone({kRed, kBlue});
    std::mt19937 rng(11);
    std::uniform_real_distribution<float> u(0.f, 1.f);
    for (int i = 0; i < 1000; ++i) {
        // Front-to-back: w1 (k1 c1 + s1) + w2 (k2 c2 + s2), all weights >= 0.
        float w1 = u(rng), w2 = (1.f - w1) * u(rng), k1 = u(rng), k2 = u(rng);
        float s1 = 0.3f * u(rng), s2 = 0.3f * u(rng);
        Rgb p;
        for (int c = 0; c < 3; ++c)
            p[std::size_t(c)] = w1 * (k1 * kRed[std::size_t(c)] + s1) + w2 * (k2 * kBlue[std::size_t(c)] + s2);
        EXPECT_TRUE(cone.contains(p, 1e-5f)) << i;
    }
    EXPECT_TRUE(cone.contains(Rgb{0.f, 0.f, 0.f}));
}

TEST(ColourCone, OtherHuesAreOutsideAndProjectOntoTheBoundary) {
    ColourCone cone({kRed, kBlue});
    EXPECT_FALSE(cone.contains(kGreen));
    Rgb q = cone.nearest(kGreen);
    // The projection is in the cone and nearer than any of its rays' points.
    EXPECT_TRUE(cone.contains(q, 1e-4f));
    float d = 0.f;
    for (int c = 0; c < 3; ++c) d += (q[std::size_t(c)] - kGreen[std::size_t(c)]) * (q[std::size_t(c)] - kGreen[std::size_t(c)]);
    for (const Rgb& g : {kRed, kBlue}) {
        for (float t = 0.f; t <= 2.f; t += 0.05f) {
            float e = 0.f;
            for (int c = 0; c < 3; ++c) e += (t * g[std::size_t(c)] - kGreen[std::size_t(c)]) * (t * g[std::size_t(c)] - kGreen[std::size_t(c)]);
            EXPECT_LE(d, e + 1e-6f);
        }
    }
    // Without white, grey is outside a red-blue cone; with white it is inside.
    EXPECT_FALSE(ColourCone({kRed, kBlue}, false).contains(Rgb{0.5f, 0.5f, 0.5f}));
    EXPECT_TRUE(cone.contains(Rgb{0.5f, 0.5f, 0.5f}));
}

TEST(ColourCone, DegenerateAndInvalidInput) {
    ColourCone whiteOnly;
    EXPECT_EQ(whiteOnly.rays().size(), 1u);
    EXPECT_TRUE(whiteOnly.contains(Rgb{0.3f, 0.3f, 0.3f}));
    EXPECT_FALSE(whiteOnly.contains(kRed));
    ColourCone none(std::vector<Rgb>{}, false);
    EXPECT_TRUE(none.rays().empty());
    EXPECT_FALSE(none.contains(kRed));
    // Black colours add nothing.
    EXPECT_EQ(ColourCone({Rgb{0.f, 0.f, 0.f}, kRed}).rays().size(), 2u);
    EXPECT_THROW(ColourCone({Rgb{-0.1f, 0.f, 0.f}}), Error);
}

TEST(FalseColour, CountsPixelsNoMixExplains) {
    const int w = 4, h = 1;
    std::vector<float> img(w * h * 4, 0.f);
    auto set = [&](int x, Rgb c, float a) {
        for (int k = 0; k < 3; ++k) img[std::size_t(4 * x + k)] = a * c[std::size_t(k)];
        img[std::size_t(4 * x + 3)] = a;
    };
    set(0, kRed, 1.f);             // explained
    set(1, kGreen, 0.8f);          // green is not a mix of red, blue, white
    set(2, Rgb{0.5f, 0.15f, 0.5f}, 1.f); // purple: a red-blue mix
    set(3, kGreen, 0.05f);         // too faint to judge
    std::vector<ColourCone> cones{ColourCone({kRed, kBlue})};
    std::vector<std::int32_t> index(w * h, 0);
    FalseColourResult r = falseColour(img.data(), w, h, index, cones);
    EXPECT_EQ(r.pixels, 3);
    EXPECT_EQ(r.falsePixels, 1);
    EXPECT_NEAR(r.fraction, 1.0 / 3.0, 1e-12);
    // A threshold above the green pixel's distance lets it pass.
    FalseColourOptions loose;
    loose.deltaE = 500.0;
    EXPECT_EQ(falseColour(img.data(), w, h, index, cones, loose).falsePixels, 0);
    // Rays that meet nothing: only white explains, so red is false too.
    std::vector<std::int32_t> none(w * h, -1);
    EXPECT_EQ(falseColour(img.data(), w, h, none, cones).falsePixels, 3);
    EXPECT_THROW(falseColour(img.data(), w, h, std::vector<std::int32_t>(2, 0), cones), Error);
}

} // namespace
} // namespace svr::eval
