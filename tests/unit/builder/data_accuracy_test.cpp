// Accuracy in data space (issue 3): at every coarse level, split voxels misclassify fewer
// level-0 voxels than the nearest pyramid and far fewer (under half) than the linear one, on the
// label phantom and on the AAL atlas; on the CT phantom split has a lower RMSE than nearest.
#include "builder/data_accuracy.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>

#include "builder/octree_builder.h"
#include "phantoms/phantom.h"
#include "readers/open_volume.h"
#include "store/brick_store.h"

namespace svr {

namespace {

namespace fs = std::filesystem;

std::vector<LevelAccuracy> buildAndMeasure(const std::function<VolumeSourcePtr()>& open, const std::string& name) {
    fs::path dir = fs::path(::testing::TempDir()) / ("svr_acc_" + name + "_" + std::to_string(getpid()));
    fs::remove_all(dir);
    VolumeSourcePtr source = open();
    BuildOptions options;
    options.showProgress = false;
    buildDataset(*source, dir.string(), options);
    auto store = BrickStore::open(dir.string());
    VolumeSourcePtr original = open();
    auto rows = measureAccuracy(*store, *original, 1, 0, false);
    fs::remove_all(dir);
    return rows;
}

const LevelAccuracy& row(const std::vector<LevelAccuracy>& rows, int level, Method m) {
    for (const auto& r : rows)
        if (r.level == level && r.method == m) return r;
    throw std::runtime_error("no row");
}

void expectSplitBestForLabels(const std::vector<LevelAccuracy>& rows, const std::string& name) {
    int levels = 0;
    for (const auto& r : rows) levels = std::max(levels, r.level);
    ASSERT_GE(levels, 2);
    for (int level = 1; level <= levels; ++level) {
        double split = row(rows, level, Method::Split).misclassified;
        double nearest = row(rows, level, Method::Nearest).misclassified;
        double linear = row(rows, level, Method::Linear).misclassified;
        std::printf("%s L%d misclassified: split %.4f%%, nearest %.4f%%, linear %.4f%%\n", name.c_str(),
                    level, 100 * split, 100 * nearest, 100 * linear);
        EXPECT_LT(split, nearest) << name << " level " << level;
        EXPECT_LT(split, 0.5 * linear) << name << " level " << level;
    }
}

} // namespace

TEST(DataAccuracy, LabelPhantomSplitBeatsNearestAndLinearAtEveryLevel) {
    auto rows = buildAndMeasure([] { return makePhantomFromSpec("phantom:labels:128x128x128"); }, "labels");
    expectSplitBestForLabels(rows, "label phantom");
}

TEST(DataAccuracy, AalAtlasSplitBeatsNearestAndLinearAtEveryLevel) {
    const std::string aal = std::string(SVR_SOURCE_DIR) + "/data/samples/aal.nii.gz";
    if (!fs::exists(aal)) GTEST_SKIP() << aal << " is missing (scripts/fetch-samples.sh data/samples)";
    auto rows = buildAndMeasure([&] { return openVolume(aal); }, "aal");
    expectSplitBestForLabels(rows, "AAL atlas");
}

TEST(DataAccuracy, CtPhantomSplitHasLowerRmseThanNearest) {
    auto rows = buildAndMeasure([] { return makePhantomFromSpec("phantom:ct:128x128x96"); }, "ct");
    for (int level = 1; level <= 2; ++level) {
        double split = row(rows, level, Method::Split).rmse, nearest = row(rows, level, Method::Nearest).rmse;
        std::printf("ct phantom L%d RMSE (HU): split %.1f, nearest %.1f, linear %.1f\n", level, split, nearest,
                    row(rows, level, Method::Linear).rmse);
        EXPECT_LT(split, nearest) << "level " << level;
    }
}

TEST(DataAccuracy, ReconstructionAtLevelZeroIsExact) {
    fs::path dir = fs::path(::testing::TempDir()) / ("svr_acc0_" + std::to_string(getpid()));
    fs::remove_all(dir);
    VolumeSourcePtr source = makePhantomFromSpec("phantom:shells:40x40x40");
    BuildOptions options;
    options.showProgress = false;
    buildDataset(*source, dir.string(), options);
    auto store = BrickStore::open(dir.string());
    VolumeSourcePtr original = makePhantomFromSpec("phantom:shells:40x40x40");
    std::vector<std::uint16_t> slice(40 * 40);
    for (int z = 0; z < 40; ++z) {
        original->readSlices(z, 1, slice.data());
        for (int y = 0; y < 40; y += 3)
            for (int x = 0; x < 40; x += 3)
                for (Method m : {Method::Split, Method::Nearest, Method::Linear})
                    ASSERT_EQ(reconstructAt(*store, m, 0, x, y, z), slice[std::size_t(y * 40 + x)]);
    }
    fs::remove_all(dir);
}

} // namespace svr
