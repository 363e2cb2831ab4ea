// fitSplitVoxel (SPEC §4) on windows built from analytic planes: sharp, partial-volume and
// split-child windows, thresholds, degenerate windows and label windows.
#include "builder/split_fit.h"
#include "builder/split_fit_kernels.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

namespace svr {
namespace {

// Child (i, j, k) of the window in the parent's units (parent centre at the origin, side 1).
Vec3 childCentre(int i, int j, int k) {
    return Vec3((float(i) - 2.5f) * 0.5f, (float(j) - 2.5f) * 0.5f, (float(k) - 2.5f) * 0.5f);
}

enum class Child { Sharp, PartialVolume, Split };

// The window of the plane dot(n, p) = d (parent units), F on the positive side.
FitWindow planeWindow(Vec3 n, float d, std::uint16_t front, std::uint16_t back, Child mode) {
    FitWindow w;
    const float childHalf = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                // In the child's own units the plane is dot(n, q) = (d - dot(n, c)) / (1/2).
                const float local = (d - dot(n, childCentre(i, j, k))) * 2.f;
                SplitVoxel& v = w.voxels[(k * 6 + j) * 6 + i];
                if (mode == Child::Sharp) {
                    v = makeUniformVoxel(local < 0.f ? front : back);
                } else if (local <= -childHalf || local >= childHalf) {
                    v = makeUniformVoxel(local < 0.f ? front : back);
                } else if (mode == Child::Split) {
                    v = makeSplitVoxel(front, back, n, local);
                } else {
                    const float f = splitParts(makeSplitVoxel(1, 0, n, local)).frontFraction;
                    v = makeUniformVoxel(
                        std::uint16_t(std::lround(float(back) + f * (float(front) - float(back)))));
                }
            }
    return w;
}

Vec3 randomNormal(std::mt19937& rng) {
    std::normal_distribution<float> gauss;
    Vec3 n;
    do n = Vec3(gauss(rng), gauss(rng), gauss(rng));
    while (length(n) < 1e-3f);
    return normalize(n);
}

// An offset whose plane crosses the parent cube at least `margin` from its extreme corners.
float randomOffset(std::mt19937& rng, Vec3 n, float margin) {
    const float half = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
    std::uniform_real_distribution<float> u(-(half - margin), half - margin);
    return u(rng);
}

double angleDegrees(Vec3 a, Vec3 b) {
    return std::acos(std::clamp(double(dot(a, b)), -1.0, 1.0)) * 180.0 / M_PI;
}

// The footprint children of a window, in uniformFootprint's order.
void footprintChildren(const FitWindow& w, SplitVoxel children[8]) {
    for (int c = 0; c < 8; ++c)
        children[c] = w.voxels[((2 + (c >> 2)) * 6 + 2 + ((c >> 1) & 1)) * 6 + 2 + (c & 1)];
}

// Whether the footprint alone makes the parent uniform (uniformFootprint), and with what value.
bool footprintUniform(const FitWindow& w, const FitParams& params, std::uint16_t& value) {
    SplitVoxel children[8], out;
    footprintChildren(w, children);
    if (!uniformFootprint(children, params, out)) return false;
    value = out.front;
    return true;
}

struct Accuracy {
    std::vector<double> angles;
    double worstAngle = 0, sumAngle = 0, worstOffset = 0, sumOffset = 0, worstValue = 0;
    int cases = 0, uniform = 0, uniformFootprint = 0;
    double meanAngle() const { return sumAngle / double(angles.size()); }
    double meanOffset() const { return sumOffset / double(angles.size()); }
    double angleQuantile(double q) {
        std::sort(angles.begin(), angles.end());
        return angles[std::size_t(q * double(angles.size() - 1))];
    }
    void print(const char* what) {
        std::printf("%-32s %d cases: normal worst %.2f mean %.2f p95 %.2f deg, offset worst %.3f "
                    "mean %.3f voxel, value worst %.0f, uniform %d (+%d of uniform footprint)\n",
                    what, cases, worstAngle, meanAngle(), angleQuantile(0.95), worstOffset,
                    meanOffset(), worstValue, uniform, uniformFootprint);
    }
};

// Fits `count` random planes and accumulates the errors of the fitted (decoded) plane. A
// uniform result counts as an error unless the footprint alone decides it (uniformFootprint:
// a sharp plane can cross the parent without reaching a child centre, a partial-volume plane
// can clip a corner by less than the threshold's worth of one child; uniform is then what the
// children say).
Accuracy measurePlanes(Child mode, int count, unsigned seed, bool label) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> lowValue(20, 80), highValue(150, 230);
    Accuracy acc;
    FitParams params;
    params.label = label;
    for (int t = 0; t < count; ++t) {
        const Vec3 n = randomNormal(rng);
        const float d = randomOffset(rng, n, 0.15f);
        std::uint16_t front = std::uint16_t(highValue(rng)), back = std::uint16_t(lowValue(rng));
        if (label) { // small label ids, either one may be the heavier
            front = std::uint16_t(front % 7 + 1);
            back = std::uint16_t(back % 7 + 10);
        }
        const FitWindow window = planeWindow(n, d, front, back, mode);
        const SplitVoxel fit = fitSplitVoxel(window, params);
        ++acc.cases;
        if (fit.uniform()) {
            std::uint16_t value;
            if (footprintUniform(window, params, value) && fit.front == value) ++acc.uniformFootprint;
            else ++acc.uniform;
            continue;
        }
        Vec3 m = decodePlaneNormal(fit.plane);
        float e = decodePlaneOffset(fit.plane);
        std::uint16_t ff = fit.front, fb = fit.back;
        if (label && ff == back) { // the fit chose the other label as F: flip it to compare
            m = -m;
            e = -e;
            std::swap(ff, fb);
        }
        const double angle = angleDegrees(n, m), offset = std::fabs(e - d);
        acc.angles.push_back(angle);
        acc.worstAngle = std::max(acc.worstAngle, angle);
        acc.sumAngle += angle;
        acc.worstOffset = std::max(acc.worstOffset, offset);
        acc.sumOffset += offset;
        acc.worstValue = std::max({acc.worstValue, std::fabs(double(ff) - front),
                                   std::fabs(double(fb) - back)});
    }
    return acc;
}

// Sharp children carry no sub-child information: planes tilted up to ~10 degrees, or shifted up
// to a quarter voxel along an axis, give the very same window (measured: a true plane 6.8
// degrees off the fitted one classifies all 216 children alike). So the worst case is bounded
// by that ambiguity, the mean by the 5 degree / 0.1 voxel target.
TEST(SplitFit, PlanesWithSharpChildren) {
    Accuracy acc = measurePlanes(Child::Sharp, 600, 101, false);
    acc.print("scalar, sharp children");
    EXPECT_EQ(acc.uniform, 0);
    EXPECT_LT(acc.angleQuantile(0.95), 6.0);
    EXPECT_LT(acc.meanAngle(), 2.5);
    EXPECT_LT(acc.worstAngle, 15.0);
    EXPECT_LT(acc.meanOffset(), 0.03);
    EXPECT_LT(acc.worstOffset, 0.26);
    EXPECT_LE(acc.worstValue, 3.0);
}

TEST(SplitFit, PlanesWithPartialVolumeChildren) {
    Accuracy acc = measurePlanes(Child::PartialVolume, 600, 102, false);
    acc.print("scalar, partial-volume children");
    EXPECT_EQ(acc.uniform, 0);
    // Corner clips below the threshold (measured: 10 of 600).
    EXPECT_LE(acc.uniformFootprint, 600 / 40);
    EXPECT_LT(acc.worstAngle, 5.0);
    EXPECT_LT(acc.worstOffset, 0.1);
    EXPECT_LE(acc.worstValue, 3.0);
}

TEST(SplitFit, PlanesWithSplitChildren) {
    Accuracy acc = measurePlanes(Child::Split, 600, 103, false);
    acc.print("scalar, split children");
    EXPECT_EQ(acc.uniform + acc.uniformFootprint, 0);
    EXPECT_LT(acc.worstAngle, 5.0);
    EXPECT_LT(acc.worstOffset, 0.1);
    EXPECT_LE(acc.worstValue, 3.0);
}

TEST(SplitFit, LabelPlanes) {
    Accuracy acc = measurePlanes(Child::Sharp, 600, 104, true);
    acc.print("labels, sharp children");
    EXPECT_EQ(acc.uniform, 0);
    EXPECT_LT(acc.angleQuantile(0.95), 6.0);
    EXPECT_LT(acc.meanAngle(), 2.5);
    EXPECT_LT(acc.worstAngle, 15.0);
    EXPECT_LT(acc.meanOffset(), 0.03);
    EXPECT_LT(acc.worstOffset, 0.26);
    EXPECT_EQ(acc.worstValue, 0.0);
}

TEST(SplitFit, LabelPlanesWithSplitChildren) {
    Accuracy acc = measurePlanes(Child::Split, 600, 105, true);
    acc.print("labels, split children");
    EXPECT_EQ(acc.uniform + acc.uniformFootprint, 0);
    EXPECT_LT(acc.worstAngle, 5.0);
    EXPECT_LT(acc.worstOffset, 0.1);
    EXPECT_EQ(acc.worstValue, 0.0);
}

// 16-bit data: the threshold scales with the stored range, the geometry does not change.
TEST(SplitFit, SixteenBitPlanes) {
    std::mt19937 rng(106);
    FitParams params;
    params.threshold = 10.f * 257.f;
    double worst = 0;
    int cornerClips = 0; // planes that change no child by the threshold (uniformFootprint)
    for (int t = 0; t < 200; ++t) {
        const Vec3 n = randomNormal(rng);
        const float d = randomOffset(rng, n, 0.15f);
        const FitWindow window = planeWindow(n, d, 52000, 3000, Child::PartialVolume);
        const SplitVoxel fit = fitSplitVoxel(window, params);
        std::uint16_t value;
        if (fit.uniform() && footprintUniform(window, params, value) && fit.front == value) {
            ++cornerClips;
            continue;
        }
        ASSERT_FALSE(fit.uniform());
        worst = std::max(worst, angleDegrees(n, decodePlaneNormal(fit.plane)));
        EXPECT_NEAR(decodePlaneOffset(fit.plane), d, 0.1);
        EXPECT_NEAR(fit.front, 52000, 600);
        EXPECT_NEAR(fit.back, 3000, 600);
    }
    EXPECT_LT(worst, 5.0);
    EXPECT_LE(cornerClips, 200 / 40);
}

FitWindow filled(std::uint16_t value) {
    FitWindow w;
    for (SplitVoxel& v : w.voxels) v = makeUniformVoxel(value);
    return w;
}

float footprintMeanOf(const FitWindow& w) {
    float sum = 0.f;
    for (int k = 2; k < 4; ++k)
        for (int j = 2; j < 4; ++j)
            for (int i = 2; i < 4; ++i) sum += w.voxels[(k * 6 + j) * 6 + i].front;
    return sum / 8.f;
}

TEST(SplitFit, ConstantRegionStaysUniform) {
    for (int value : {0, 1, 117, 255, 40000, 65535}) {
        const SplitVoxel fit = fitSplitVoxel(filled(std::uint16_t(value)), FitParams());
        EXPECT_TRUE(fit.uniform());
        EXPECT_EQ(fit.front, value);
        EXPECT_EQ(fit.plane, 0u);
    }
}

// Noise within the threshold (early out) and Gaussian noise wider than the threshold whose
// two-means centres still lie closer than it: both stay uniform with the footprint mean.
TEST(SplitFit, NoiseBelowThresholdStaysUniform) {
    std::mt19937 rng(107);
    std::uniform_int_distribution<int> small(-4, 4);
    std::normal_distribution<float> gauss(0.f, 3.f);
    for (int t = 0; t < 400; ++t) {
        FitWindow w;
        for (SplitVoxel& v : w.voxels) {
            const int noise = t % 2 ? small(rng) : int(std::lround(gauss(rng)));
            v = makeUniformVoxel(std::uint16_t(100 + noise));
        }
        const SplitVoxel fit = fitSplitVoxel(w, FitParams());
        ASSERT_TRUE(fit.uniform()) << t;
        EXPECT_NEAR(fit.front, footprintMeanOf(w), 0.5f);
    }
}

// With sharp children the two-means centres are exactly F and B: a contrast at the threshold
// splits, one unit below does not.
TEST(SplitFit, ContrastThreshold) {
    std::mt19937 rng(108);
    FitParams params; // threshold 10
    for (int t = 0; t < 200; ++t) {
        const Vec3 n = randomNormal(rng);
        const float d = randomOffset(rng, n, 0.3f);
        FitWindow above = planeWindow(n, d, 111, 100, Child::Sharp);
        std::uint16_t same;
        if (footprintUniform(above, params, same)) continue;
        const SplitVoxel split = fitSplitVoxel(above, params);
        EXPECT_FALSE(split.uniform()) << t;
        EXPECT_FALSE(fitSplitVoxel(planeWindow(n, d, 110, 100, Child::Sharp), params).uniform());
        const SplitVoxel flat = fitSplitVoxel(planeWindow(n, d, 109, 100, Child::Sharp), params);
        EXPECT_TRUE(flat.uniform()) << t;
    }
}

// Any window gives a finite, encodable voxel whose values lie within the window's range.
void expectValid(const FitWindow& w, const SplitVoxel& fit, bool label) {
    int lo = 65535, hi = 0;
    bool present[2] = {false, false};
    for (const SplitVoxel& v : w.voxels) {
        lo = std::min({lo, int(v.front), int(v.back)});
        hi = std::max({hi, int(v.front), int(v.back)});
        present[0] |= v.front == fit.front || v.back == fit.front;
        present[1] |= v.front == fit.back || v.back == fit.back;
    }
    EXPECT_GE(std::min(fit.front, fit.back), lo);
    EXPECT_LE(std::max(fit.front, fit.back), hi);
    if (label) {
        EXPECT_TRUE(present[0] && present[1]) << "labels are never averaged";
    }
    if (fit.uniform()) {
        EXPECT_EQ(fit.plane, 0u);
        return;
    }
    const Vec3 n = decodePlaneNormal(fit.plane);
    const float d = decodePlaneOffset(fit.plane);
    EXPECT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
    EXPECT_NEAR(length(n), 1.f, 1e-4f);
    EXPECT_TRUE(std::fabs(d) <= kSplitOffsetRange);
    // The plane crosses the cube: it leaves at least a thousandth of it on each side.
    const float f = splitParts(fit).frontFraction;
    EXPECT_GE(f, 1e-3f);
    EXPECT_LE(f, 1.f - 1e-3f);
}

TEST(SplitFit, ChildrenEqualApronDifferent) {
    FitWindow w = filled(200);
    for (int k = 2; k < 4; ++k)
        for (int j = 2; j < 4; ++j)
            for (int i = 2; i < 4; ++i) w.voxels[(k * 6 + j) * 6 + i] = makeUniformVoxel(50);
    SplitVoxel fit = fitSplitVoxel(w, FitParams()); // symmetric: no gradient
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, 50);
    // An apron that differs on one side only: the plane lies at the cube's face, outside it.
    FitWindow side = filled(50);
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 4; i < 6; ++i) side.voxels[(k * 6 + j) * 6 + i] = makeUniformVoxel(200);
    fit = fitSplitVoxel(side, FitParams());
    expectValid(side, fit, false);
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, 50);
}

TEST(SplitFit, SymmetricWindowsGiveUniformOrValidPlanes) {
    FitWindow checker, slab, shell;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                const int index = (k * 6 + j) * 6 + i;
                checker.voxels[index] = makeUniformVoxel((i + j + k) % 2 ? 200 : 50);
                slab.voxels[index] = makeUniformVoxel(k == 2 || k == 3 ? 200 : 50);
                const bool inner = i > 0 && i < 5 && j > 0 && j < 5 && k > 0 && k < 5;
                shell.voxels[index] = makeUniformVoxel(inner ? 30 : 220);
            }
    for (const FitWindow* w : {&checker, &slab, &shell}) {
        const SplitVoxel fit = fitSplitVoxel(*w, FitParams());
        expectValid(*w, fit, false);
        EXPECT_TRUE(fit.uniform()); // all three cancel the gradient exactly
    }
    EXPECT_EQ(fitSplitVoxel(checker, FitParams()).front, 125);
    EXPECT_EQ(fitSplitVoxel(slab, FitParams()).front, 200);
}

TEST(SplitFit, PlaneMissingTheCubeGivesTheHoldingSide) {
    std::mt19937 rng(109);
    for (int t = 0; t < 300; ++t) {
        const Vec3 n = randomNormal(rng);
        const float half = 0.5f * (std::fabs(n.x) + std::fabs(n.y) + std::fabs(n.z));
        const Child mode = t % 2 ? Child::PartialVolume : Child::Split;
        SplitVoxel fit = fitSplitVoxel(planeWindow(n, half + 0.3f, 200, 40, mode), FitParams());
        EXPECT_TRUE(fit.uniform()) << t;
        EXPECT_NEAR(fit.front, 40, 2);
        fit = fitSplitVoxel(planeWindow(n, -half - 0.3f, 200, 40, mode), FitParams());
        EXPECT_TRUE(fit.uniform()) << t;
        EXPECT_NEAR(fit.front, 200, 2);
    }
}

// Random windows, half of them with split children: never NaN, never out of range.
TEST(SplitFit, RandomWindowsGiveValidVoxels) {
    std::mt19937 rng(110);
    std::uniform_int_distribution<int> value(0, 255), label(0, 3), coin(0, 3);
    for (int t = 0; t < 400; ++t) {
        const bool isLabel = t % 2 == 1;
        FitWindow w;
        for (SplitVoxel& v : w.voxels) {
            const int a = isLabel ? 3 * label(rng) : value(rng);
            const int b = isLabel ? 3 * label(rng) : value(rng);
            v = t % 4 >= 2 && coin(rng) == 0
                    ? makeSplitVoxel(std::uint16_t(a), std::uint16_t(b), randomNormal(rng), 0.3f)
                    : makeUniformVoxel(std::uint16_t(a));
        }
        FitParams params;
        params.label = isLabel;
        expectValid(w, fitSplitVoxel(w, params), isLabel);
    }
}

// Labels, ordered by weight: 5 on i <= 2 (1.75 of the axis weight), 9 on i = 3, 4 (1.5) and
// 13 on i = 5 (0.25). F and B are the two heaviest, the normal runs from 9 to 5 (-x).
TEST(SplitFit, ThreeLabelsKeepTheTwoHeaviest) {
    FitWindow w;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i)
                w.voxels[(k * 6 + j) * 6 + i] = makeUniformVoxel(i <= 2 ? 5 : (i <= 4 ? 9 : 13));
    FitParams params;
    params.label = true;
    const SplitVoxel fit = fitSplitVoxel(w, params);
    ASSERT_FALSE(fit.uniform());
    EXPECT_EQ(fit.front, 5);
    EXPECT_EQ(fit.back, 9);
    EXPECT_LT(angleDegrees(decodePlaneNormal(fit.plane), Vec3(-1, 0, 0)), 1.0);
    EXPECT_NEAR(decodePlaneOffset(fit.plane), 0.f, 0.02f);
}

TEST(SplitFit, MinorLabelBelowTheFractionIsUniform) {
    FitParams params;
    params.label = true; // minor fraction 5 %; the window's total weight is 3.5^3 = 42.9
    FitWindow w = filled(3);
    w.voxels[0] = makeUniformVoxel(7); // weight 1/64
    w.voxels[(2 * 6 + 2) * 6 + 2] = makeUniformVoxel(7); // a footprint child, weight 1: 2.4 %
    SplitVoxel fit = fitSplitVoxel(w, params);
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, 3);
    // Label 7 below the plane i + j + k = 6.5, which cuts footprint child (2, 2, 2) off.
    const float axisWeight[6] = {0.25f, 0.5f, 1.f, 1.f, 0.5f, 0.25f};
    float minor = 0.f, total = 0.f;
    for (int k = 0; k < 6; ++k)
        for (int j = 0; j < 6; ++j)
            for (int i = 0; i < 6; ++i) {
                const float weight = axisWeight[i] * axisWeight[j] * axisWeight[k];
                const bool seven = i + j + k <= 6;
                w.voxels[(k * 6 + j) * 6 + i] = makeUniformVoxel(seven ? 7 : 3);
                minor += seven ? weight : 0.f;
                total += weight;
            }
    params.minorLabelFraction = minor / total - 0.01f;
    fit = fitSplitVoxel(w, params);
    ASSERT_FALSE(fit.uniform());
    EXPECT_EQ(fit.front, 3);
    EXPECT_EQ(fit.back, 7);
    EXPECT_LT(angleDegrees(decodePlaneNormal(fit.plane), normalize(Vec3(1, 1, 1))), 1.0);
    params.minorLabelFraction = minor / total + 0.01f;
    fit = fitSplitVoxel(w, params);
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, 3);
}

// The footprint decides first: an interface in the window's apron that no footprint child
// shows leaves the parent uniform, with the children's label or rounded mean; one child past
// the threshold (or split) hands the window to the fit.
TEST(SplitFit, UniformFootprintIsUniformWhateverTheApronHolds) {
    FitParams scalar;
    FitWindow w = planeWindow(Vec3(1, 0, 0), 1.2f, 200, 40, Child::Sharp); // x > 1.2: outside
    for (int c = 0; c < 8; ++c) // footprint values 40..47: within the threshold of 10
        w.voxels[((2 + (c >> 2)) * 6 + 2 + ((c >> 1) & 1)) * 6 + 2 + (c & 1)] = makeUniformVoxel(std::uint16_t(40 + c));
    SplitVoxel fit = fitSplitVoxel(w, scalar);
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, 44); // (40 + ... + 47) / 8 = 43.5, rounded up
    SplitVoxel children[8], out;
    footprintChildren(w, children);
    EXPECT_TRUE(uniformFootprint(children, scalar, out));
    children[7] = makeUniformVoxel(50); // 10 apart from 40: the threshold is reached
    EXPECT_FALSE(uniformFootprint(children, scalar, out));
    children[7] = makeSplitVoxel(44, 41, Vec3(0, 0, 1), 0.f); // a split child needs the fit
    EXPECT_FALSE(uniformFootprint(children, scalar, out));

    FitParams label;
    label.label = true;
    FitWindow l = planeWindow(normalize(Vec3(1, 1, 0)), 0.9f, 5, 9, Child::Sharp);
    std::uint16_t value = 0;
    ASSERT_TRUE(footprintUniform(l, label, value));
    fit = fitSplitVoxel(l, label);
    EXPECT_TRUE(fit.uniform());
    EXPECT_EQ(fit.front, value);
    footprintChildren(l, children);
    children[0] = makeUniformVoxel(std::uint16_t(value == 5 ? 9 : 5)); // one other label
    EXPECT_FALSE(uniformFootprint(children, label, out));
}

// The AVX2 build of the fit (chosen at run time) against the baseline build: the same bits on
// every kind of window, so a database does not depend on the machine that built it.
TEST(SplitFit, Avx2BuildGivesTheSameBits) {
    if (!fitAvx2Available()) GTEST_SKIP() << "no AVX2 on this CPU";
    std::mt19937 rng(111);
    std::uniform_int_distribution<int> value(0, 255), coin(0, 3);
    std::normal_distribution<float> gauss(0.f, 3.f);
    int compared = 0, split = 0;
    for (int t = 0; t < 1200; ++t) {
        FitParams params;
        params.label = t % 5 == 4;
        Child mode = t % 3 == 0 ? Child::Sharp : (t % 3 == 1 ? Child::PartialVolume : Child::Split);
        if (params.label && mode == Child::PartialVolume) mode = Child::Sharp; // labels: no mixing
        const Vec3 n = randomNormal(rng);
        FitWindow w = planeWindow(n, randomOffset(rng, n, 0.05f), params.label ? 3 : 190,
                                  params.label ? 8 : 40, mode);
        if (t % 7 == 0 && !params.label) // noise, and now and then a random split child
            for (SplitVoxel& v : w.voxels)
                v = coin(rng) == 0 && t % 2
                        ? makeSplitVoxel(std::uint16_t(value(rng)), std::uint16_t(value(rng)),
                                         randomNormal(rng), 0.2f)
                        : makeUniformVoxel(std::uint16_t(
                              std::lround(std::clamp(float(v.front) + gauss(rng), 0.f, 255.f))));
        const SplitVoxel a = fitSplitVoxelBaseline(w, params), b = fitSplitVoxelAvx2(w, params);
        ASSERT_EQ(a.front, b.front) << t;
        ASSERT_EQ(a.back, b.back) << t;
        ASSERT_EQ(a.plane, b.plane) << t;
        ++compared;
        split += !a.uniform();
    }
    EXPECT_EQ(compared, 1200);
    EXPECT_GT(split, 1000);
}

} // namespace
} // namespace svr
