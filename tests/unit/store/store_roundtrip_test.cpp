// A dataset written with DatasetWriter reads back brick for brick, with its node index, its
// metadata, and split and linear level 0 served from nearest level 0; split bricks come with
// the gradient normals of their uniform voxels (store/uniform_normals.h), nearest bricks with
// their neighbours' one-voxel apron.
#include <gtest/gtest.h>

#include "store/store_format.h"
#include "store_test_util.h"

namespace svr::test {
namespace {

void expectDatasetReadsBack(const TestDataset& t) {
    auto store = BrickStore::open(t.dir);
    const LevelGeometry& g = store->geometry();
    ASSERT_EQ(g.levelCount, t.metadata.geometry.levelCount);
    for (const auto& [packed, original] : t.bricks) {
        BrickPtr b = store->brick(original.key);
        ASSERT_TRUE(sameBrick(served(t, original), *b)) << store::brickName(original.key);
        EXPECT_EQ(b->apron, original.key.method == Method::Split ? 0 : 1);
        NodeInfo want = expectedNode(original), got = store->node(original.key);
        EXPECT_EQ(got.flags, want.flags) << store::brickName(original.key);
        EXPECT_EQ(got.minValue, want.minValue);
        EXPECT_EQ(got.maxValue, want.maxValue);
        EXPECT_EQ(got.splitPercent, want.splitPercent);
        EXPECT_EQ(b->uniform, want.uniform());
    }
}

TEST(StoreRoundTrip, EightBitDataset) {
    ScratchDir scratch;
    expectDatasetReadsBack(writeDataset(scratch / "ds", {40, 33, 20}, 8, 8, 11));
}

TEST(StoreRoundTrip, SixteenBitDatasetWithLargerBricks) {
    ScratchDir scratch;
    expectDatasetReadsBack(writeDataset(scratch / "ds", {70, 40, 33}, 16, 16, 12));
}

TEST(StoreRoundTrip, SplitLevelZeroIsServedFromNearest) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 20, 9}, 8, 8, 13);
    auto store = BrickStore::open(t.dir);
    const LevelGeometry& g = store->geometry();
    int checked = 0;
    for (std::uint32_t z = 0; z < g.bricks[0][2]; ++z)
        for (std::uint32_t y = 0; y < g.bricks[0][1]; ++y)
            for (std::uint32_t x = 0; x < g.bricks[0][0]; ++x) {
                BrickKey sk{Method::Split, 0, x, y, z}, nk{Method::Nearest, 0, x, y, z};
                const Brick& nearest = t.bricks.at(nk.pack());
                BrickPtr split = store->brick(sk);
                EXPECT_EQ(split->key, sk);
                EXPECT_EQ(split->apron, 0);
                auto values = expandValues(nearest);
                auto voxels = expandSplit(*split);
                ASSERT_EQ(values.size(), voxels.size());
                Brick asSplit; // nearest's voxels as uniform split voxels, normals added below
                asSplit.key = sk;
                asSplit.edge = nearest.edge;
                for (std::uint16_t v : values) asSplit.split.push_back(makeUniformVoxel(v));
                const auto normals = expandSplit(withUniformNormals(t, asSplit));
                for (std::size_t i = 0; i < values.size(); ++i) {
                    ASSERT_EQ(voxels[i].front, values[i]);
                    ASSERT_EQ(voxels[i].back, values[i]);
                    ASSERT_EQ(voxels[i].plane, split->uniform ? 0u : normals[i].plane);
                }
                NodeInfo sn = store->node(sk), nn = store->node(nk);
                EXPECT_EQ(sn.flags, nn.flags);
                EXPECT_EQ(sn.minValue, nn.minValue);
                EXPECT_EQ(sn.maxValue, nn.maxValue);
                EXPECT_EQ(sn.splitPercent, 0);
                ++checked;
            }
    EXPECT_EQ(checked, 3 * 3 * 2);
}

TEST(StoreRoundTrip, LinearLevelZeroIsNearestWithTheNeighboursApron) {
    ScratchDir scratch;
    // 33 and 20 are not multiples of 8: the last bricks are partial, so the clamp at the
    // volume's end is exercised too.
    TestDataset t = writeDataset(scratch / "ds", {20, 33, 12}, 8, 16, 21);
    auto store = BrickStore::open(t.dir);
    const LevelGeometry& g = store->geometry();
    const auto dims = t.metadata.volume.dims;
    auto clamp = [](std::int64_t v, std::int64_t n) { return v < 0 ? 0 : (v >= n ? n - 1 : v); };
    int checked = 0;
    for (std::uint32_t z = 0; z < g.bricks[0][2]; ++z)
        for (std::uint32_t y = 0; y < g.bricks[0][1]; ++y)
            for (std::uint32_t x = 0; x < g.bricks[0][0]; ++x) {
                BrickKey key{Method::Linear, 0, x, y, z};
                EXPECT_FALSE(t.bricks.count(key.pack())) << "linear level 0 must not be stored";
                BrickPtr b = store->brick(key);
                ASSERT_EQ(b->key, key);
                ASSERT_EQ(b->apron, 1);
                const std::vector<std::uint16_t> v = expandValues(*b);
                const int s = b->stride();
                std::uint16_t lo = 0xffff, hi = 0;
                for (int k = 0; k < s; ++k)
                    for (int j = 0; j < s; ++j)
                        for (int i = 0; i < s; ++i) {
                            const std::uint16_t want = sourceVoxel(
                                t, clamp(std::int64_t(x) * 8 + i - 1, dims[0]),
                                clamp(std::int64_t(y) * 8 + j - 1, dims[1]),
                                clamp(std::int64_t(z) * 8 + k - 1, dims[2]));
                            ASSERT_EQ(v[std::size_t((k * s + j) * s + i)], want)
                                << store::brickName(key) << " voxel " << i << "," << j << "," << k;
                            lo = std::min(lo, want);
                            hi = std::max(hi, want);
                        }
                EXPECT_EQ(b->minValue, lo);
                EXPECT_EQ(b->maxValue, hi);
                NodeInfo n = store->node(key);
                EXPECT_TRUE(n.exists());
                EXPECT_EQ(n.minValue, lo) << "the node is the exact range, apron included";
                EXPECT_EQ(n.maxValue, hi);
                EXPECT_EQ(n.uniform(), lo == hi);
                EXPECT_EQ(b->uniform, lo == hi);
                ++checked;
            }
    EXPECT_EQ(checked, 3 * 5 * 2);
}

TEST(StoreRoundTrip, LinearLevelZeroIsUniformWhenItsApronIs) {
    ScratchDir scratch;
    DatasetMetadata m = makeMetadata(makeVolume({24, 8, 8}, 8), 8);
    auto nearest = [](std::uint32_t x, std::uint16_t value) {
        Brick b;
        b.key = {Method::Nearest, 0, x, 0, 0};
        b.edge = 8;
        b.uniform = true;
        b.uniformValue = b.minValue = b.maxValue = value;
        return b;
    };
    // The third brick is 9 but for its first x column, which is 7 like its neighbour.
    Brick third;
    third.key = {Method::Nearest, 0, 2, 0, 0};
    third.edge = 8;
    third.values.assign(512, 9);
    for (int i = 0; i < 512; i += 8) third.values[std::size_t(i)] = 7;
    auto node = [](std::uint16_t lo, std::uint16_t hi) {
        NodeInfo n;
        n.flags = std::uint8_t(NodeInfo::kNodeExists | (lo == hi ? NodeInfo::kNodeUniform : 0));
        n.minValue = lo;
        n.maxValue = hi;
        return n;
    };
    {
        DatasetWriter w(scratch / "ds", false);
        w.putBrick(nearest(0, 7));
        w.putBrick(nearest(1, 7));
        w.putBrick(third);
        w.putNode({Method::Linear, 0, 0, 0, 0}, node(7, 7));
        w.putNode({Method::Linear, 0, 1, 0, 0}, node(7, 7)); // its apron reaches only the 7s
        w.putNode({Method::Linear, 0, 2, 0, 0}, node(7, 9));
        w.commit(m);
    }
    auto store = BrickStore::open(scratch / "ds");
    for (std::uint32_t x : {0u, 1u}) {
        BrickPtr b = store->brick({Method::Linear, 0, x, 0, 0});
        EXPECT_TRUE(b->uniform) << x;
        EXPECT_EQ(b->uniformValue, 7);
    }
    BrickPtr last = store->brick({Method::Linear, 0, 2, 0, 0});
    ASSERT_FALSE(last->uniform);
    EXPECT_EQ(last->values[std::size_t(5 * 10 * 10 + 5 * 10 + 0)], 7); // the apron: brick 1
    EXPECT_EQ(last->values[std::size_t(5 * 10 * 10 + 5 * 10 + 2)], 9);
    EXPECT_EQ(last->values[std::size_t(5 * 10 * 10 + 5 * 10 + 9)], 9); // clamped at the end
}

TEST(StoreRoundTrip, UniformSplitVoxelsCarryTheRampsGradientAcrossBrickBorders) {
    ScratchDir scratch;
    DatasetMetadata m = makeMetadata(makeVolume({16, 8, 8}, 8), 8);
    auto ramp = [](int x, int y, int z) { return std::uint16_t(2 * x + 3 * y + 5 * z); };
    {
        DatasetWriter w(scratch / "ds", false);
        for (std::uint32_t bx = 0; bx < 2; ++bx) {
            Brick b;
            b.key = {Method::Nearest, 0, bx, 0, 0};
            b.edge = 8;
            std::uint16_t lo = 0xffff, hi = 0;
            for (int z = 0; z < 8; ++z)
                for (int y = 0; y < 8; ++y)
                    for (int x = 0; x < 8; ++x) {
                        b.values.push_back(ramp(int(bx) * 8 + x, y, z));
                        lo = std::min(lo, b.values.back());
                        hi = std::max(hi, b.values.back());
                    }
            w.putBrick(b);
            NodeInfo n;
            n.flags = NodeInfo::kNodeExists;
            n.minValue = bx == 0 ? lo : ramp(7, 0, 0); // the apron reaches one voxel over
            n.maxValue = bx == 0 ? ramp(8, 7, 7) : hi;
            w.putNode({Method::Linear, 0, bx, 0, 0}, n);
        }
        w.commit(m);
    }
    auto store = BrickStore::open(scratch / "ds");
    const Vec3 want = normalize(Vec3(2.f, 3.f, 5.f));
    int checked = 0;
    for (std::uint32_t bx = 0; bx < 2; ++bx) {
        BrickPtr b = store->brick({Method::Split, 0, bx, 0, 0});
        ASSERT_FALSE(b->uniform);
        for (int z = 1; z < 7; ++z)
            for (int y = 1; y < 7; ++y)
                for (int x = 0; x < 8; ++x) {
                    const int gx = int(bx) * 8 + x;
                    if (gx == 0 || gx == 15) continue; // the volume's border: one-sided
                    const SplitVoxel& v = b->split[std::size_t((z * 8 + y) * 8 + x)];
                    ASSERT_TRUE(v.uniform());
                    ASSERT_NE(v.plane, 0u) << gx << "," << y << "," << z;
                    // Within the octahedral encoding's 0.15 degree, on brick faces (x 7, 8) too.
                    EXPECT_GT(dot(decodeUniformNormal(v.plane), want), 0.99999f) << gx << "," << y << "," << z;
                    ++checked;
                }
    }
    EXPECT_EQ(checked, 14 * 6 * 6);
}

TEST(StoreRoundTrip, LinearLevelZeroNodeThatDisagreesIsAnError) {
    ScratchDir scratch;
    DatasetMetadata m = makeMetadata(makeVolume({8, 8, 8}, 8), 8);
    std::mt19937 rng(3);
    {
        DatasetWriter w(scratch / "ds", false);
        w.putBrick(makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 8, BrickStyle::Random, rng));
        NodeInfo wrong;
        wrong.flags = NodeInfo::kNodeExists;
        wrong.minValue = 0;
        wrong.maxValue = 1;
        w.putNode({Method::Linear, 0, 0, 0, 0}, wrong);
        EXPECT_THROW(w.putNode({Method::Linear, 1, 0, 0, 0}, wrong), Error);
        EXPECT_THROW(w.putNode({Method::Nearest, 0, 0, 0, 0}, wrong), Error);
        w.commit(m);
    }
    auto store = BrickStore::open(scratch / "ds");
    try {
        store->brick({Method::Linear, 0, 0, 0, 0});
        FAIL() << "no error";
    } catch (const StoreError& e) {
        EXPECT_NE(std::string(e.what()).find("disagrees with the node index"), std::string::npos) << e.what();
    }
}

TEST(StoreRoundTrip, KeysOutsideTheGeometry) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 14);
    auto store = BrickStore::open(t.dir);
    const LevelGeometry& g = store->geometry();
    for (BrickKey k : {BrickKey{Method::Nearest, 0, 3, 0, 0}, BrickKey{Method::Linear, 0, 0, 2, 0},
                       BrickKey{Method::Split, std::uint8_t(g.levelCount), 0, 0, 0},
                       BrickKey{Method(3), 0, 0, 0, 0}}) {
        EXPECT_FALSE(store->node(k).exists());
        EXPECT_THROW(store->brick(k), StoreError);
    }
    EXPECT_TRUE(store->node({Method::Nearest, 0, 2, 1, 1}).exists());
}

TEST(StoreRoundTrip, AbsentBrickInsideTheGeometry) {
    ScratchDir scratch;
    DatasetMetadata m = makeMetadata(makeVolume({16, 8, 8}, 8), 8);
    std::mt19937 rng(1);
    {
        DatasetWriter w(scratch / "ds", false);
        w.putBrick(makeBrick({Method::Nearest, 0, 0, 0, 0}, 8, 8, BrickStyle::Random, rng));
        w.commit(m);
    }
    auto store = BrickStore::open(scratch / "ds");
    EXPECT_TRUE(store->node({Method::Nearest, 0, 0, 0, 0}).exists());
    EXPECT_FALSE(store->node({Method::Nearest, 0, 1, 0, 0}).exists());
    EXPECT_THROW(store->brick({Method::Nearest, 0, 1, 0, 0}), StoreError);
    EXPECT_THROW(store->brick({Method::Split, 0, 1, 0, 0}), StoreError);
    EXPECT_NO_THROW(store->brick({Method::Split, 0, 0, 0, 0}));
}

TEST(StoreRoundTrip, MetadataIsFilledFromWhatWasWritten) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {40, 33, 20}, 8, 16, 15);
    auto store = BrickStore::open(t.dir);
    const DatasetMetadata& m = store->metadata();
    EXPECT_EQ(m.formatVersion, kFormatVersion);
    EXPECT_EQ(m.build, t.metadata.build);
    EXPECT_EQ(m.histogram, t.metadata.histogram);
    ASSERT_EQ(int(m.levels.size()), m.geometry.levelCount);
    for (int l = 0; l < m.geometry.levelCount; ++l) {
        EXPECT_EQ(m.levels[l].bricks, m.geometry.brickCount(l));
        std::int64_t uniform = 0;
        for (const auto& [packed, b] : t.bricks) {
            BrickKey k = BrickKey::unpack(packed);
            Method counted = l == 0 ? Method::Nearest : Method::Split;
            if (k.level == l && k.method == counted && expectedNode(b).uniform()) ++uniform;
        }
        EXPECT_EQ(m.levels[l].uniformBricks, uniform);
        EXPECT_EQ(m.levels[l].storedBytes[0] == 0, l == 0);
        EXPECT_GT(m.levels[l].storedBytes[1], 0u);
    }
    // One dataset is one folder holding one file: no region files, nothing else.
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(t.dir)) names.push_back(e.path().filename());
    EXPECT_EQ(names, std::vector<std::string>{"bricks.db"});
}

TEST(StoreRoundTrip, ManyStoresOnOneDatasetAtOnce) {
    ScratchDir scratch;
    TestDataset t = writeDataset(scratch / "ds", {20, 12, 9}, 8, 8, 16);
    std::vector<std::shared_ptr<BrickStore>> stores;
    for (int i = 0; i < 8; ++i) stores.push_back(BrickStore::open(t.dir));
    for (const auto& [packed, original] : t.bricks)
        for (auto& s : stores) ASSERT_TRUE(sameBrick(served(t, original), *s->brick(original.key)));
}

} // namespace
} // namespace svr::test
