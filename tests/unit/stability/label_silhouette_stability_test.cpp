// Label outlines at coarse levels (issue 5: on label data at tau = 8, split voxels have a lower
// silhouette error than nearest). A ball of 8 labels (one per octant, like the atlas's regions)
// in empty space, built by the real builder: its outline is convex everywhere, the case where
// the label fit took its plane offset from the whole 6x6x6 window, whose apron pulled planes
// inside the surface, so split voxels shrank the outline more at every coarser level and lost
// to nearest on the atlas (docs/EVALUATION.md, "The atlas silhouette"). Expectations:
//  - in data space (at level-0 centres) split keeps the ball's volume: at every level it loses
//    less than 2 % more of the ball than it gains (measured before the fix: 0.2, 3.1, 13.0 % at
//    levels 1, 2, 3; after: 0.0, 0.1, 1.0 %; nearest: 2.2, 8.5, 8.5 %);
//  - in the image, over four oblique views with opaque labels, split's silhouette error (XOR
//    of alpha > 0.5 against nearest at level 0) is below nearest's at tau 8 and 16 (levels 2
//    and 3; before the fix 0.053 against nearest's 0.044 at tau 8; after 0.032).
// Not asserted: tau 4 (level 1), where nearest's blocks are one voxel from the reference's
// staircase and win (0.019 against split's 0.023), and which side split's outline lies on: its
// planes follow the surface the staircase averages, so in oblique views they stay inside the
// staircase's corners by a fraction of a level-0 voxel at every level.
#include <cmath>

#include "builder/data_accuracy.h"
#include "stability_util.h"

namespace svr::stability {
namespace {

constexpr int kSide = 64;
constexpr double kRadius = 26.3;

std::uint16_t ballLabel(std::int64_t x, std::int64_t y, std::int64_t z) {
    const double c = 0.5 * kSide, dx = double(x) + 0.5 - c, dy = double(y) + 0.5 - c,
                 dz = double(z) + 0.5 - c;
    if (dx * dx + dy * dy + dz * dz > kRadius * kRadius) return 0;
    return std::uint16_t(1 + (dx > 0) + 2 * (dy > 0) + 4 * (dz > 0));
}

struct MaskDiff {
    std::int64_t reference = 0, extra = 0, missing = 0;
    double error() const { return double(extra + missing) / double(reference); }
};

MaskDiff compare(const RenderResult& test, const RenderResult& ref) {
    MaskDiff d;
    for (std::size_t i = 3; i < ref.image.rgbaF.size(); i += 4) {
        const bool r = ref.image.rgbaF[i] > 0.5f, t = test.image.rgbaF[i] > 0.5f;
        d.reference += r;
        d.extra += t && !r;
        d.missing += r && !t;
    }
    return d;
}

TEST(Stability, LabelOutlinesKeepTheirSizeAtCoarseLevels) {
    VolumeInfo info = info8(kSide, kSide, kSide, {1.0, 1.0, 1.0}, VolumeKind::Label);
    FunctionSource source(info, ballLabel);
    auto d = buildTemp(source, 8);
    ASSERT_EQ(d->store->geometry().levelCount, 4);

    const std::vector<LevelAccuracy> rows = measureAccuracy(*d->store, source, 1, 2, false);
    for (const LevelAccuracy& row : rows) {
        if (row.method == Method::Linear) continue;
        const double net = row.foregroundLost - row.foregroundGained;
        RecordProperty("level" + std::to_string(row.level) + "_" + toString(row.method) +
                           "_net_lost_percent",
                       std::to_string(100.0 * net));
        if (row.method == Method::Split) {
            EXPECT_LT(net, 0.02) << "level " << row.level << ": split shrinks the ball (lost "
                                 << row.foregroundLost << ", gained " << row.foregroundGained
                                 << ")";
        }
    }

    auto rendererOwner = makeTestRenderer();
    Renderer& r = *rendererOwner;
    const Vec3 centre(0.5f * kSide, 0.5f * kSide, 0.5f * kSide);
    const Vec3 directions[] = {Vec3(1.f, 0.7f, 0.4f), Vec3(-0.6f, 1.f, -0.3f),
                               Vec3(0.2f, -0.5f, 1.f), Vec3(-1.f, -0.8f, 0.9f)};
    for (float tau : {4.f, 8.f, 16.f}) { // levels 1, 2, 3
        MaskDiff split, nearest;
        for (const Vec3& dir : directions) {
            // 96 pixels over 60 mm: a level-L voxel spans 1.6 * 2^L pixels.
            View v = orthographicView(centre + normalize(dir) * 150.f, centre, Vec3(0, 0, 1),
                                      30.f, 96, 96);
            v.transferFunction.labelOpacity = 1.f;
            const RenderResult ref = renderF(r, *d->store, v, Method::Nearest, 0.f, false);
            const MaskDiff s = compare(renderF(r, *d->store, v, Method::Split, tau), ref);
            const MaskDiff n = compare(renderF(r, *d->store, v, Method::Nearest, tau), ref);
            split.reference += s.reference;
            split.extra += s.extra;
            split.missing += s.missing;
            nearest.reference += n.reference;
            nearest.extra += n.extra;
            nearest.missing += n.missing;
        }
        RecordProperty("tau" + std::to_string(int(tau)) + "_silhouette",
                       "split " + std::to_string(split.error()) + " (+" +
                           std::to_string(split.extra) + " -" + std::to_string(split.missing) +
                           "), nearest " + std::to_string(nearest.error()));
        if (tau >= 8.f) {
            EXPECT_LT(split.error(), nearest.error())
                << "tau " << tau << ": split added " << split.extra << " pixels and missed "
                << split.missing << " of " << split.reference;
        }
    }
}

} // namespace
} // namespace svr::stability
