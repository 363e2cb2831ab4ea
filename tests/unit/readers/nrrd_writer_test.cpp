// The NRRD writer: what it writes reads back exactly (8- and 16-bit, scalar and label, names,
// mapping, orientation; attached or detached, raw or gzip, either byte order), and a failed write
// leaves no file behind.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "readers/nrrd_writer.h"
#include "readers/open_volume.h"
#include "test_files.h"

namespace svr {
namespace {

using test::readAll;

test::MemorySource makeSource(int storedBits, VolumeKind kind) {
    VolumeInfo info;
    info.dims = {{9, 7, 11}};
    info.spacing = {{0.957, 0.957, 1.5}};
    info.storedBits = storedBits;
    info.kind = kind;
    info.name = "phantom head";
    if (kind == VolumeKind::Scalar) {
        info.mapping.slope = storedBits == 16 ? 1.0 : 4.0;
        info.mapping.intercept = -1024.0;
        info.mapping.unit = "HU";
    } else {
        info.labels = {{1, "Skull", {{230, 220, 200, 255}}},
                       {7, "Grey matter", {{120, 120, 120, 128}}},
                       {300, "odd|name", {{1, 2, 3, 4}}}};
    }
    std::vector<std::uint16_t> values(std::size_t(info.voxelCount()));
    const std::uint32_t top = storedBits == 8 ? 256 : 65536;
    for (std::size_t i = 0; i < values.size(); ++i)
        values[i] = std::uint16_t((i * 2654435761u >> 7) % top);
    return test::MemorySource(info, values);
}

void expectSameInfo(const VolumeInfo& a, const VolumeInfo& b) {
    EXPECT_EQ(a.dims, b.dims);
    EXPECT_EQ(a.spacing, b.spacing);
    EXPECT_EQ(a.directions, b.directions);
    EXPECT_EQ(a.origin, b.origin);
    EXPECT_EQ(a.kind, b.kind);
    EXPECT_EQ(a.storedBits, b.storedBits);
    EXPECT_EQ(a.name, b.name);
    if (a.kind == VolumeKind::Scalar) {
        EXPECT_DOUBLE_EQ(a.mapping.slope, b.mapping.slope);
        EXPECT_DOUBLE_EQ(a.mapping.intercept, b.mapping.intercept);
        EXPECT_EQ(a.mapping.unit, b.mapping.unit);
    }
    ASSERT_EQ(a.labels.size(), b.labels.size());
    for (std::size_t i = 0; i < a.labels.size(); ++i) {
        EXPECT_EQ(a.labels[i].value, b.labels[i].value);
        EXPECT_EQ(a.labels[i].name, b.labels[i].name);
        EXPECT_EQ(a.labels[i].rgba, b.labels[i].rgba);
    }
}

TEST(NrrdWriter, RoundTripsEveryVariant) {
    test::TempFolder dir;
    for (int bits : {8, 16})
        for (VolumeKind kind : {VolumeKind::Scalar, VolumeKind::Label})
            for (bool gz : {false, true})
                for (bool detached : {false, true})
                    for (ByteOrder order : {ByteOrder::Little, ByteOrder::Big}) {
                        if (kind == VolumeKind::Label && bits == 8)
                            continue; // label 300 needs 16 bits
                        const std::string tag = std::to_string(bits) + toString(kind) +
                                                (gz ? "g" : "r") + (detached ? "d" : "a") +
                                                toString(order);
                        SCOPED_TRACE(tag);
                        auto source = makeSource(bits, kind);
                        NrrdWriteOptions o;
                        o.gzip = gz;
                        o.detached = detached;
                        o.order = order;
                        const std::string path = dir.file(tag + (detached ? ".nhdr" : ".nrrd"));
                        writeNrrd(source, path, o);
                        auto back = openVolume(path);
                        expectSameInfo(source.info(), back->info());
                        EXPECT_EQ(readAll(*back), readAll(source));
                        if (detached) {
                            EXPECT_TRUE(std::filesystem::exists(detachedDataPath(path, gz)));
                        }
                    }
}

TEST(NrrdWriter, EightBitLabelsRoundTrip) {
    test::TempFolder dir;
    auto source = makeSource(8, VolumeKind::Label);
    VolumeInfo info = source.info();
    info.labels.pop_back(); // labels up to 255 only
    test::MemorySource eight(info, readAll(source));
    writeNrrd(eight, dir.file("l8.nrrd"));
    auto back = openVolume(dir.file("l8.nrrd"));
    expectSameInfo(info, back->info());
    EXPECT_EQ(back->info().sourceType, VoxelType::UInt8);
    EXPECT_EQ(readAll(*back, 3), readAll(eight));
}

TEST(NrrdWriter, OrientationAndOriginRoundTrip) {
    test::TempFolder dir;
    auto source = makeSource(16, VolumeKind::Scalar);
    VolumeInfo info = source.info();
    info.directions = {{{{0, 1, 0}}, {{-1, 0, 0}}, {{0, 0, 1}}}};
    info.origin = {{-120.5, 88.25, 3}};
    test::MemorySource turned(info, readAll(source));
    writeNrrd(turned, dir.file("turned.nrrd"));
    EXPECT_NE(test::readFile(dir.file("turned.nrrd")).find("space directions:"), std::string::npos);
    auto back = openVolume(dir.file("turned.nrrd"));
    expectSameInfo(info, back->info());
}

TEST(NrrdWriter, AFailedWriteLeavesNoFile) {
    test::TempFolder dir;
    for (bool detached : {false, true}) {
        auto source = makeSource(16, VolumeKind::Scalar);
        source.failAtSlice(5);
        NrrdWriteOptions o;
        o.detached = detached;
        o.gzip = detached;
        const std::string path = dir.file(detached ? "fail.nhdr" : "fail.nrrd");
        EXPECT_THROW(writeNrrd(source, path, o), Error);
        EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << "left behind in " << dir.path();
    }
}

TEST(NrrdWriter, UnwritablePathIsAnErrorNamingIt) {
    auto source = makeSource(8, VolumeKind::Scalar);
    try {
        writeNrrd(source, "/nonexistent-folder/out.nrrd");
        FAIL() << "expected svr::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("/nonexistent-folder/out.nrrd"), std::string::npos);
    }
}

TEST(NrrdWriter, EightBitSourceWithAWideValueIsAnError) {
    test::TempFolder dir;
    auto source = makeSource(8, VolumeKind::Scalar);
    std::vector<std::uint16_t> values = readAll(source);
    values[10] = 300;
    test::MemorySource bad(source.info(), values);
    EXPECT_THROW(writeNrrd(bad, dir.file("bad.nrrd")), Error);
    EXPECT_FALSE(std::filesystem::exists(dir.file("bad.nrrd")));
}

} // namespace
} // namespace svr
