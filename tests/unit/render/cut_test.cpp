// The cut: leaves partition the volume at every tau, refine towards the eye, skip empty
// space by the TF, and fall back to ancestors when a brick is not available.
#include <gtest/gtest.h>

#include "render_test_util.h"

namespace svr {
namespace {

using test::MemoryProvider;
using test::MemoryVolume;

MemoryVolume oddVolume() {
    MemoryVolume v;
    v.info = test::scalarInfo(23, 17, 9);
    v.brickEdge = 4;
    v.value = [](int i, int j, int k) { return std::uint16_t(i < 11 ? 0 : 100 + (i * 7 + j * 3 + k) % 50); };
    return v;
}

// Counts how often each level-0 voxel is covered by a leaf.
std::vector<int> coverage(const Cut& cut, const VolumeInfo& info) {
    std::vector<int> hits(std::size_t(info.voxelCount()), 0);
    for (const CutNode& n : cut.nodes) {
        if (!n.leaf) continue;
        for (int k = int(n.lo.z); k < int(n.hi.z); ++k)
            for (int j = int(n.lo.y); j < int(n.hi.y); ++j)
                for (int i = int(n.lo.x); i < int(n.hi.x); ++i)
                    ++hits[std::size_t((k * info.dims[1] + j) * info.dims[0] + i)];
    }
    return hits;
}

View viewFrom(Vec3 eye, float tolerance) {
    View v;
    v.camera.position = eye;
    v.camera.focalPoint = Vec3(11.5f, 8.5f, 4.5f);
    v.camera.viewUp = Vec3(0.f, 0.f, 1.f);
    v.camera.viewAngle = 60.f;
    v.width = 64;
    v.height = 48;
    v.tolerance = tolerance;
    v.transferFunction = test::constantOpacity(0.1f);
    return v;
}

TEST(Cut, LeavesPartitionTheVolumeAtEveryTolerance) {
    MemoryProvider p(oddVolume());
    std::int64_t lastLeaves = -1;
    for (float tau : {0.f, 0.5f, 1.f, 2.f, 4.f, 8.f, 16.f, 1e6f}) {
        // Cameras that see the whole volume: every voxel exactly once. A camera inside it:
        // what lies behind is culled, the rest still at most once.
        for (Vec3 eye : {Vec3(11.f, -30.f, 4.f), Vec3(60.f, 40.f, 30.f), Vec3(5.f, 5.f, 5.f)}) {
            bool inside = eye.x == 5.f;
            auto f = test::prepare(p, viewFrom(eye, tau));
            for (int h : coverage(f->cut, p.volume())) {
                if (inside) {
                    ASSERT_LE(h, 1) << "tau " << tau;
                } else {
                    ASSERT_EQ(h, 1) << "tau " << tau;
                }
            }
            EXPECT_EQ(f->cut.missing, 0);
        }
        auto f = test::prepare(p, viewFrom(Vec3(11.f, -30.f, 4.f), tau));
        if (lastLeaves >= 0) {
            EXPECT_LE(f->cut.leaves, lastLeaves);
        }
        lastLeaves = f->cut.leaves;
    }
    EXPECT_EQ(lastLeaves, 1); // huge tau: the root alone
}

TEST(Cut, RefinesNearTheEye) {
    MemoryProvider p(oddVolume());
    auto f = test::prepare(p, viewFrom(Vec3(-40.f, 8.f, 4.f), 3.f));
    int nearLevel = 99, farLevel = -1;
    for (const CutNode& n : f->cut.nodes) {
        if (!n.leaf) continue;
        if (n.lo.x == 0.f) nearLevel = std::min(nearLevel, int(n.level));
        if (n.hi.x == 23.f) farLevel = std::max(farLevel, int(n.level));
    }
    EXPECT_LT(nearLevel, farLevel);
}

TEST(Cut, EmptySpaceIsDroppedByTheTransferFunction) {
    MemoryProvider p(oddVolume());
    View v = viewFrom(Vec3(11.f, -30.f, 4.f), 0.f);
    v.transferFunction.opacities = {OpacityPoint{0, 0.f}, OpacityPoint{99, 0.f},
                                    OpacityPoint{100, 0.5f}};
    auto f = test::prepare(p, v);
    std::vector<int> hits = coverage(f->cut, p.volume());
    const VolumeInfo& info = p.volume();
    for (int k = 0; k < 9; ++k)
        for (int j = 0; j < 17; ++j)
            for (int i = 0; i < 23; ++i) {
                int h = hits[std::size_t((k * info.dims[1] + j) * info.dims[0] + i)];
                if (i >= 11) {
                    EXPECT_EQ(h, 1); // every opaque voxel covered once
                }
                if (i < 8) {
                    EXPECT_EQ(h, 0); // whole empty bricks dropped
                }
            }
}

TEST(Cut, MissingBricksUseTheirResidentAncestors) {
    MemoryProvider p(oddVolume());
    int top = p.geometry().levelCount - 1;
    auto coarseOnly = [top](const BrickKey& k) { return k.level >= top - 1; };
    auto f = test::prepare(p, viewFrom(Vec3(11.f, -30.f, 4.f), 0.f), coarseOnly);
    EXPECT_GT(f->cut.missing, 0);
    for (int h : coverage(f->cut, p.volume())) ASSERT_EQ(h, 1);
    for (const BrickKey& k : f->cut.slots) EXPECT_GE(k.level, top - 1);
    for (const CutNode& n : f->cut.nodes)
        if (n.leaf && n.slot >= 0) {
            EXPECT_GE(int(n.level), top - 1);
        }
}

TEST(Cut, ClipBoxAndFrustumDropNodes) {
    MemoryProvider p(oddVolume());
    View v = viewFrom(Vec3(11.f, -30.f, 4.f), 0.f);
    auto all = test::prepare(p, v);
    // Looking away from the volume: nothing in the frustum.
    v.camera.focalPoint = Vec3(11.f, -60.f, 4.f);
    auto away = test::prepare(p, v);
    EXPECT_TRUE(away->cut.nodes.empty());
    EXPECT_GT(all->cut.leaves, 0);

    // A clip box: leaves lie inside it, and a box round part of the data keeps fewer of them.
    v = viewFrom(Vec3(11.f, -30.f, 4.f), 0.f);
    CutParams params;
    params.method = v.method;
    params.tolerance = v.tolerance;
    params.clip = Box{Vec3(14.f, 2.f, 1.f), Vec3(20.f, 9.f, 6.f)};
    Cut clipped = buildCut(p, all->tf, Camera::make(v.camera, v.width, v.height), params);
    EXPECT_GT(clipped.leaves, 0);
    EXPECT_LT(clipped.leaves, all->cut.leaves);
    for (const CutNode& n : clipped.nodes)
        for (int a = 0; a < 3; ++a) {
            EXPECT_GE(n.lo[a], params.clip.lo[a]);
            EXPECT_LE(n.hi[a], params.clip.hi[a]);
        }
    // A box beside the volume: nothing is left.
    params.clip = Box{Vec3(30.f, 0.f, 0.f), Vec3(40.f, 17.f, 9.f)};
    EXPECT_TRUE(buildCut(p, all->tf, Camera::make(v.camera, v.width, v.height), params).nodes.empty());
}

} // namespace
} // namespace svr
