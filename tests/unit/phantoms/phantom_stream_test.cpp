#include "phantoms/phantom.h"

#include <gtest/gtest.h>

#include <sys/resource.h>

#include <chrono>
#include <set>
#include <vector>

#include "core/error.h"

namespace svr {

namespace {

std::uint64_t fnv(const std::uint16_t* data, std::size_t count,
                  std::uint64_t h = 1469598103934665603ull) {
    for (std::size_t i = 0; i < count; ++i) {
        h ^= data[i];
        h *= 1099511628211ull;
    }
    return h;
}

// Every voxel, read `chunk` slices at a time.
std::vector<std::uint16_t> readAll(VolumeSource& source, std::int64_t chunk) {
    const VolumeInfo& info = source.info();
    std::vector<std::uint16_t> all(std::size_t(info.voxelCount()));
    for (std::int64_t z = 0; z < info.dims[2]; z += chunk) {
        std::int64_t n = std::min(chunk, info.dims[2] - z);
        source.readSlices(z, n, all.data() + z * info.sliceVoxels());
    }
    return all;
}

std::uint64_t hashAll(VolumeSource& source, std::int64_t chunk = 4) {
    auto all = readAll(source, chunk);
    return fnv(all.data(), all.size());
}

long maxRssKb() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_maxrss;
}

} // namespace

TEST(PhantomStream, SameInputsSameVoxels) {
    for (const std::string& name : phantomNames()) {
        auto a = makePhantom(name, {40, 36, 30}, 5);
        auto b = makePhantom(name, {40, 36, 30}, 5);
        EXPECT_EQ(hashAll(*a), hashAll(*b)) << name;
    }
}

TEST(PhantomStream, SeedsChangeTheNoiseOnly) {
    auto a = readAll(*makePhantom("ct", {48, 48, 40}, 1), 8);
    auto b = readAll(*makePhantom("ct", {48, 48, 40}, 2), 8);
    std::size_t differ = 0;
    int worst = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        int d = std::abs(int(a[i]) - int(b[i]));
        differ += d != 0;
        worst = std::max(worst, d);
    }
    EXPECT_GT(differ, a.size() / 3) << "the noise must follow the seed";
    EXPECT_LE(worst, 7) << "the scene must not: only +-3 of noise each";
    // Label scenes have no noise: the seed leaves them alone.
    EXPECT_EQ(hashAll(*makePhantom("labels", {32, 32, 32}, 1)),
              hashAll(*makePhantom("labels", {32, 32, 32}, 2)));
}

TEST(PhantomStream, ChunkingDoesNotMatter) {
    for (const std::string& name : phantomNames()) {
        auto source = makePhantom(name, {33, 29, 23});
        std::uint64_t one = hashAll(*source, 1);
        for (std::int64_t chunk : {2, 5, 7, 23}) {
            source->rewind();
            EXPECT_EQ(hashAll(*source, chunk), one) << name << " in chunks of " << chunk;
        }
    }
}

TEST(PhantomStream, RewindAndOrder) {
    auto source = makePhantom("ct", {16, 16, 12});
    std::vector<std::uint16_t> slab(16 * 16 * 3), again(slab.size());
    source->readSlices(0, 3, slab.data());
    EXPECT_THROW(source->readSlices(2, 1, again.data()), Error);  // backwards without rewind
    source->readSlices(5, 2, again.data());                       // skipping ahead is fine
    EXPECT_THROW(source->readSlices(11, 2, again.data()), Error); // past the end
    EXPECT_THROW(source->readSlices(-1, 1, again.data()), Error);
    source->rewind();
    source->readSlices(0, 3, again.data());
    EXPECT_EQ(slab, again);
}

TEST(PhantomStream, LabelValuesAreKnownLabels) {
    auto source = createPhantom("labels", {64, 64, 64});
    auto all = readAll(*source, 16);
    std::set<std::uint16_t> seen(all.begin(), all.end());
    const auto& labels = source->info().labels;
    EXPECT_EQ(*seen.begin(), 0);
    EXPECT_LE(*seen.rbegin(), labels.size());
    // At 64^3 the thickest solids all show; the thinnest (a few are 0.4% of the size) may not.
    EXPECT_GE(seen.size(), labels.size() - 3);
    EXPECT_GT(std::count(all.begin(), all.end(), 0), std::ptrdiff_t(all.size() / 3));
}

TEST(PhantomStream, ScalarPhantomsStayInTheirValues) {
    std::set<std::uint16_t> shellValues = {0, 40, 80, 120, 160, 200, 240, 255};
    auto shells = readAll(*makePhantom("shells", {40, 40, 40}), 8);
    std::set<std::uint16_t> seen(shells.begin(), shells.end());
    EXPECT_EQ(seen, shellValues) << "every shell shows, and nothing else";
    auto sheets = readAll(*makePhantom("sheets", {48, 48, 48}), 8);
    std::set<std::uint16_t> sheetValues(sheets.begin(), sheets.end());
    EXPECT_GE(sheetValues.size(), 10u);
    EXPECT_GT(std::count(sheets.begin(), sheets.end(), 0), std::ptrdiff_t(sheets.size() * 9 / 10));
}

TEST(PhantomStream, StatuesSizeIsInstantAndStreamed) {
    long rssBefore = maxRssKb();
    auto start = std::chrono::steady_clock::now();
    PhantomPtr statues = createPhantom("labels", {1911, 1908, 1813});
    double constructSeconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_LT(constructSeconds, 0.5) << "construction must not generate anything";
    EXPECT_EQ(statues->sourceBytes(), 1911ull * 1908ull * 1813ull);

    const std::int64_t slice = statues->info().sliceVoxels();
    std::vector<std::uint16_t> slab(std::size_t(slice * 2));
    statues->readSlices(400, 2, slab.data()); // through the ball, column, ring and block
    std::set<std::uint16_t> seen(slab.begin(), slab.end());
    EXPECT_GE(seen.size(), 5u);
    // A few voxels agree with the scene's own point test.
    for (std::int64_t i = 0; i < slice; i += 99991) {
        std::int64_t x = i % 1911, y = i / 1911;
        Vec3 centre{float(x) + 0.5f, float(y) + 0.5f, 400.5f};
        EXPECT_EQ(float(slab[std::size_t(i)]), statues->truthAt(centre)) << x << "," << y;
    }
    // Memory: the slab and little else (the whole volume would be 13 GB).
    EXPECT_LT(maxRssKb() - rssBefore, 200 * 1024);
}

} // namespace svr
