// Stability on features thinner than a coarse voxel (SPEC §9): the sheets phantom's one-voxel
// sheets, one-voxel-walled tubes and rods, at every tau. Expectation: finite frames always; at
// level 0 all three methods show the sheets; at coarse levels the averaged (linear) pyramid
// dilutes a one-voxel sheet with its empty neighbours below the TF threshold, while split voxels
// keep the sheet's own value on their F side, so split covers at least as many opaque pixels as
// linear, and still some (measured at 96x72: tau 16 keeps 87 of level 0's 1240 pixels with
// alpha > 0.5; the F slab of a sheet is 1/8 of a level-3 voxel thick, so most turn translucent).
// The method comparison runs without empty-space skipping; the last test checks that skipping
// changes nothing, which fails today (see its comment).
#include <algorithm>

#include "phantoms/phantom.h"
#include "stability_util.h"

namespace svr::stability {
namespace {

View sheetsView() {
    View v = perspectiveView(Vec3(-50, -80, 110), Vec3(32, 32, 32), Vec3(0, 0, 1), 40.f, 96, 72);
    v.transferFunction.colors = {ColorPoint{0, 0.2f, 0.4f, 1}, ColorPoint{255, 1, 0.3f, 0.1f}};
    v.transferFunction.opacities = {OpacityPoint{0, 0}, OpacityPoint{79, 0}, OpacityPoint{80, 0.9f},
                                    OpacityPoint{255, 0.9f}};
    return v;
}

TEST(Stability, OneVoxelSheetsAndTubesAtCoarseLevels) {
    PhantomPtr sheets = createPhantom("sheets", {64, 64, 64});
    auto d = buildTemp(*sheets, 8);
    View v = sheetsView();
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    std::int64_t level0 = 0;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            ASSERT_TRUE(sane(renderF(r, *d->store, v, m, tau))) << toString(m) << " tau " << tau;
            RenderResult res = renderF(r, *d->store, v, m, tau, false);
            ASSERT_TRUE(sane(res)) << toString(m) << " tau " << tau;
            if (tau == 0.f) {
                EXPECT_GT(coverage(res), 300) << toString(m) << ": the sheets are visible at level 0";
                if (m == Method::Nearest) level0 = coverage(res);
            }
        }
    for (float tau : {4.f, 16.f}) {
        std::int64_t split = coverage(renderF(r, *d->store, v, Method::Split, tau, false));
        std::int64_t linear = coverage(renderF(r, *d->store, v, Method::Linear, tau, false));
        EXPECT_GE(split, linear) << "tau " << tau;
        EXPECT_GT(split, 0) << "tau " << tau;
        RecordProperty("coverage_tau" + std::to_string(int(tau)),
                       std::to_string(split) + " split, " + std::to_string(linear) + " linear, " +
                           std::to_string(level0) + " level 0");
    }
}

// SPEC §6: empty-space skipping must change nothing. A coarse nearest brick (the median of
// mostly empty children) is uniform 0 and a coarse linear brick's mean stays below the TF
// threshold, so a cut that dropped subtrees on a node's own range would lose the one-voxel
// sheets below them at every tau; the cut drops a subtree only when its subtree range has no
// opacity (cut.h), and this checks that skipping leaves every pixel as it is.
TEST(Stability, EmptySpaceSkippingKeepsThinFeatures) {
    PhantomPtr sheets = createPhantom("sheets", {64, 64, 64});
    auto d = buildTemp(*sheets, 8);
    View v = sheetsView();
    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    for (Method m : kMethods)
        for (float tau : kTaus) {
            RenderResult skipped = renderF(r, *d->store, v, m, tau, true);
            RenderResult full = renderF(r, *d->store, v, m, tau, false);
            float worst = 0.f;
            for (std::size_t i = 0; i < full.image.rgbaF.size(); ++i)
                worst = std::max(worst, std::fabs(skipped.image.rgbaF[i] - full.image.rgbaF[i]));
            EXPECT_LE(worst, 1e-4f) << toString(m) << " tau " << tau;
        }
}

} // namespace
} // namespace svr::stability
