// Raw input: every voxel type, both byte orders, plain and gzip files, offsets, slab sizes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"
#include "readers/open_volume.h"
#include "volume/volume_stats.h"
#include "test_files.h"

namespace svr {
namespace {

using test::encode;
using test::readAll;

constexpr std::int64_t W = 7, H = 5, D = 6, N = W * H * D;

// Deterministic values spread over the type's range (including its extremes).
template <typename T> std::vector<T> sampleValues(double lo, double hi) {
    std::vector<T> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = T(lo + (hi - lo) * double((i * 37) % N) / double(N - 1));
    return v;
}

OpenOptions rawOptions(VoxelType type, ByteOrder order) {
    OpenOptions o;
    o.rawDims = {{W, H, D}};
    o.rawType = type;
    o.rawOrder = order;
    o.rawSpacing = {{0.5, 0.75, 2.0}};
    return o;
}

template <typename T>
void checkType(VoxelType type, const std::vector<T>& values,
               const std::vector<std::uint16_t>& expected, int storedBits) {
    test::TempFolder dir;
    for (bool big : {false, true}) {
        for (bool gz : {false, true}) {
            SCOPED_TRACE(std::string(toString(type)) + (big ? " big" : " little") +
                         (gz ? " gzip" : " raw"));
            const std::string path =
                dir.file(std::string("v") + (big ? "b" : "l") + (gz ? ".raw.gz" : ".raw"));
            std::string bytes = encode(values, big);
            test::writeFile(path, gz ? test::gzip(bytes) : bytes);
            auto source =
                openVolume(path, rawOptions(type, big ? ByteOrder::Big : ByteOrder::Little));
            const VolumeInfo& info = source->info();
            EXPECT_EQ(info.dims, (std::array<std::int64_t, 3>{{W, H, D}}));
            EXPECT_EQ(info.spacing, (std::array<double, 3>{{0.5, 0.75, 2.0}}));
            EXPECT_EQ(info.sourceType, type);
            EXPECT_EQ(info.storedBits, storedBits);
            EXPECT_EQ(readAll(*source), expected);
        }
    }
}

TEST(RawReader, UInt8IsStoredAsIs) {
    auto v = sampleValues<std::uint8_t>(0, 255);
    checkType(VoxelType::UInt8, v, std::vector<std::uint16_t>(v.begin(), v.end()), 8);
}

TEST(RawReader, Int8IsShiftedBy128AndMappedBack) {
    auto v = sampleValues<std::int8_t>(-128, 127);
    std::vector<std::uint16_t> expected;
    for (auto x : v)
        expected.push_back(std::uint16_t(x + 128));
    checkType(VoxelType::Int8, v, expected, 8);
    test::TempFolder dir;
    test::writeFile(dir.file("a.raw"), encode(v, false));
    auto source = openVolume(dir.file("a.raw"), rawOptions(VoxelType::Int8, ByteOrder::Little));
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(0), -128.0);
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(255), 127.0);
}

TEST(RawReader, UInt16IsStoredAsIs) {
    auto v = sampleValues<std::uint16_t>(0, 65535);
    checkType(VoxelType::UInt16, v, v, 16);
}

TEST(RawReader, Int16IsShiftedBy32768AndMappedBack) {
    auto v = sampleValues<std::int16_t>(-32768, 32767);
    std::vector<std::uint16_t> expected;
    for (auto x : v)
        expected.push_back(std::uint16_t(x + 32768));
    checkType(VoxelType::Int16, v, expected, 16);
    test::TempFolder dir;
    test::writeFile(dir.file("a.raw"), encode(v, false));
    auto source = openVolume(dir.file("a.raw"), rawOptions(VoxelType::Int16, ByteOrder::Little));
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(expected[3]), double(v[3]));
}

// A type stored by its range [lo, hi] (the finite values'): each value at round((v - lo) /
// (hi - lo) * 65535), NaN and -inf at 0, +inf at 65535, and the mapping back to lo and hi.
template <typename T>
void checkScaledOverRange(VoxelType type, const std::vector<T>& v, double lo, double hi,
                          double tolerance) {
    std::vector<std::uint16_t> expected;
    for (T t : v) {
        const double x = double(t);
        expected.push_back(std::isnan(x) || x < lo ? 0
                           : x > hi                ? 65535
                                  : std::uint16_t(std::lround((x - lo) / (hi - lo) * 65535.0)));
    }
    checkType(type, v, expected, 16);
    test::TempFolder dir;
    test::writeFile(dir.file("s.raw"), encode(v, true));
    auto source = openVolume(dir.file("s.raw"), rawOptions(type, ByteOrder::Big));
    EXPECT_NEAR(source->info().mapping.toReal(0), lo, tolerance);
    EXPECT_NEAR(source->info().mapping.toReal(65535), hi, tolerance);
}

TEST(RawReader, Float32UsesMinMaxOfAPrePass) {
    checkScaledOverRange(VoxelType::Float32, sampleValues<float>(-3.5, 1000.25), -3.5, 1000.25,
                         1e-6);
}

TEST(RawReader, Float64UsesMinMaxOfTheFiniteValues) {
    auto v = sampleValues<double>(-1e6, 2.5e7);
    v[3] = std::nan("");
    v[4] = -HUGE_VAL;
    v[5] = HUGE_VAL;
    double lo = INFINITY, hi = -INFINITY;
    for (double x : v)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    checkScaledOverRange(VoxelType::Float64, v, lo, hi, 1e-3);
}

// Integers wider than 16 bits whose values span at most 65536 keep every value: stored as
// v - min, mapped back exactly.
template <typename T>
void checkExactWide(VoxelType type, T lo) {
    std::vector<T> v(N); // lo .. lo + 65535, in integers (a double cannot hold 2^64 - 1)
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = T(lo + T((i * 37) % N * 65535 / (N - 1)));
    const T min = *std::min_element(v.begin(), v.end());
    EXPECT_EQ(*std::max_element(v.begin(), v.end()) - min, T(65535));
    std::vector<std::uint16_t> expected;
    for (T x : v)
        expected.push_back(std::uint16_t(x - min));
    checkType(type, v, expected, 16);
    test::TempFolder dir;
    test::writeFile(dir.file("w.raw"), encode(v, false));
    auto source = openVolume(dir.file("w.raw"), rawOptions(type, ByteOrder::Little));
    for (std::size_t i : {0u, 7u, 100u})
        EXPECT_DOUBLE_EQ(source->info().mapping.toReal(expected[i]), double(v[i])) << i;
}

TEST(RawReader, WideIntegersOfA16BitRangeAreStoredExactly) {
    checkExactWide<std::int32_t>(VoxelType::Int32, -1024);
    checkExactWide<std::uint32_t>(VoxelType::UInt32, 4000000000u);
    checkExactWide<std::int64_t>(VoxelType::Int64, -5000000000000);
    checkExactWide<std::uint64_t>(VoxelType::UInt64, 18446744073709486080u); // 2^64 - 65536
}

TEST(RawReader, WideIntegersOfAWiderRangeAreScaledOverIt) {
    auto v = sampleValues<std::int32_t>(-2e9, 2e9);
    checkScaledOverRange(VoxelType::Int32, v, *std::min_element(v.begin(), v.end()),
                         *std::max_element(v.begin(), v.end()), 1e-3);
}

// Near 2^62 a double steps by 1024: the difference to the minimum must be taken before it is
// rounded to a double, or 65536 distinct values collapse into a hundred.
TEST(RawReader, WideIntegersFarFromZeroKeepTheirStepsWhenScaled) {
    std::vector<std::int64_t> v(N);
    const std::int64_t base = std::int64_t(1) << 62;
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = base + 2 * ((i * 37) % N) * 1000; // spans 2 (N - 1) 1000 > 65535
    test::TempFolder dir;
    test::writeFile(dir.file("far.raw"), encode(v, false));
    auto source = openVolume(dir.file("far.raw"), rawOptions(VoxelType::Int64, ByteOrder::Little));
    const auto got = readAll(*source);
    const double span = 2.0 * double(N - 1) * 1000.0;
    for (std::int64_t i = 0; i < N; ++i)
        ASSERT_EQ(got[std::size_t(i)],
                  std::uint16_t(std::lround(double(v[std::size_t(i)] - base) / span * 65535.0)))
            << i;
}

TEST(RawReader, RangesNoDoubleStepCanMapAreRefusedSayingSo) {
    test::TempFolder dir;
    for (double hi : {5e-324, 1.7976931348623157e308}) {
        std::vector<double> v(N, 0.0);
        v[1] = hi;
        v[2] = -1.7976931348623157e308 * (hi > 1);
        test::writeFile(dir.file("r.raw"), encode(v, false));
        try {
            openVolume(dir.file("r.raw"), rawOptions(VoxelType::Float64, ByteOrder::Little));
            ADD_FAILURE() << "range up to " << hi << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("a range that 16-bit steps cannot map"),
                      std::string::npos)
                << e.what();
        }
    }
}

// The builder takes a mapped type's stored range from the source instead of a pass of its own:
// it must be the range the voxels have.
TEST(RawReader, AMappedTypeKnowsTheStoredRangeItsVoxelsHave) {
    test::TempFolder dir;
    auto check = [&](const auto& v, VoxelType type, bool known) {
        SCOPED_TRACE(toString(type));
        test::writeFile(dir.file("r.raw"), encode(v, false));
        auto source = openVolume(dir.file("r.raw"), rawOptions(type, ByteOrder::Little));
        const auto range = source->storedRange();
        ASSERT_EQ(range.has_value(), known);
        if (!known) return;
        const VolumeStats stats = computeStats(*source, false);
        EXPECT_EQ(range->lo, stats.minStored);
        EXPECT_EQ(range->hi, stats.maxStored);
    };
    check(sampleValues<float>(-3.5, 1000.25), VoxelType::Float32, true);
    check(sampleValues<double>(7, 7), VoxelType::Float64, true); // constant: 0..0
    check(sampleValues<std::int32_t>(-1000, 3000), VoxelType::Int32, true);
    check(sampleValues<std::uint64_t>(0, 1e12), VoxelType::UInt64, true);
    std::vector<std::int64_t> far(std::size_t(N), std::int64_t(1) << 62);
    far[1] += 66047; // scaled: its maximum must still be stored as 65535
    far[2] += 1000;
    check(far, VoxelType::Int64, true);
    check(sampleValues<std::int16_t>(-1000, 3000), VoxelType::Int16, false); // needs a pass
}

TEST(RawReader, LabelsOfEveryWideTypeAreKeptAndOutOfRangeOnesRefused) {
    test::TempFolder dir;
    auto check = [&](auto zero, VoxelType type) {
        using T = decltype(zero);
        SCOPED_TRACE(toString(type));
        std::vector<T> v(N);
        for (std::int64_t i = 0; i < N; ++i)
            v[std::size_t(i)] = T(i % 7 * 9000);
        OpenOptions o = rawOptions(type, ByteOrder::Big);
        o.kind = VolumeKind::Label;
        test::writeFile(dir.file("l.raw"), encode(v, true));
        auto got = readAll(*openVolume(dir.file("l.raw"), o));
        for (std::int64_t i = 0; i < N; ++i)
            ASSERT_EQ(got[std::size_t(i)], std::uint16_t(i % 7 * 9000)) << i;
        v[11] = std::is_floating_point_v<T> ? T(65536) : std::numeric_limits<T>::max();
        const std::string shown = std::is_floating_point_v<T>
                                      ? std::string("65536")
                                      : std::to_string(std::numeric_limits<T>::max());
        test::writeFile(dir.file("l.raw"), encode(v, true));
        try {
            readAll(*openVolume(dir.file("l.raw"), o));
            ADD_FAILURE() << "label " << shown << " accepted";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("label value " + shown + " at voxel (4,1,0)"),
                      std::string::npos)
                << e.what();
        }
    };
    check(std::uint32_t(), VoxelType::UInt32);
    check(std::int32_t(), VoxelType::Int32);
    check(std::uint64_t(), VoxelType::UInt64);
    check(std::int64_t(), VoxelType::Int64);
    check(double(), VoxelType::Float64);
}

TEST(RawReader, OffsetSkipsAHeaderAndSlabSizesAgree) {
    test::TempFolder dir;
    auto v = sampleValues<std::uint16_t>(0, 60000);
    test::writeFile(dir.file("h.raw"), std::string(100, 'x') + encode(v, false));
    OpenOptions o = rawOptions(VoxelType::UInt16, ByteOrder::Little);
    o.rawOffset = 100;
    auto source = openVolume(dir.file("h.raw"), o);
    for (std::int64_t slab : {1, 2, 4, 6}) {
        SCOPED_TRACE(slab);
        EXPECT_EQ(readAll(*source, slab), v);
    }
}

TEST(RawReader, LabelKindKeepsIntegerLabels) {
    test::TempFolder dir;
    std::vector<std::int16_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::int16_t(i % 9 * 1000);
    test::writeFile(dir.file("l.raw"), encode(v, false));
    OpenOptions o = rawOptions(VoxelType::Int16, ByteOrder::Little);
    o.kind = VolumeKind::Label;
    auto source = openVolume(dir.file("l.raw"), o);
    EXPECT_EQ(source->info().kind, VolumeKind::Label);
    auto got = readAll(*source);
    for (std::int64_t i = 0; i < N; ++i)
        EXPECT_EQ(got[std::size_t(i)], std::uint16_t(v[std::size_t(i)]));
}

TEST(RawReader, MissingDimsForHeaderlessFileIsAnError) {
    test::TempFolder dir;
    test::writeFile(dir.file("noheader.dat"), std::string(4096, '\x01'));
    try {
        openVolume(dir.file("noheader.dat"));
        FAIL() << "expected svr::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("noheader.dat"), std::string::npos);
        EXPECT_NE(std::string(e.what()).find("--raw-dims"), std::string::npos);
    }
}

} // namespace
} // namespace svr
