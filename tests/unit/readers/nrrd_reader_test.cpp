// NRRD: attached and detached, raw and gzip, both byte orders, every type spelling, spacing from
// spacings or space directions, 2-D images, 4-D with a size-1 axis or a series, byte skip,
// svr_* keys.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "readers/nrrd_reader.h"
#include "readers/open_volume.h"
#include "test_files.h"

namespace svr {
namespace {

using test::encode;
using test::readAll;

constexpr std::int64_t W = 6, H = 4, D = 5, N = W * H * D;

std::vector<std::int16_t> ramp() {
    std::vector<std::int16_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::int16_t(i * 523 % 60000 - 30000);
    return v;
}

std::vector<std::uint16_t> storedInt16(const std::vector<std::int16_t>& v) {
    std::vector<std::uint16_t> out;
    for (auto x : v)
        out.push_back(std::uint16_t(x + 32768));
    return out;
}

std::string header(const std::string& type, const std::string& endian, const std::string& encoding,
                   const std::string& extra = "") {
    return "NRRD0004\n# a comment\ntype: " + type +
           "\ndimension: 3\nsizes: 6 4 5\nspacings: 0.5 1 2.5\n" +
           (endian.empty() ? "" : "endian: " + endian + "\n") + "encoding: " + encoding + "\n" +
           extra;
}

TEST(NrrdReader, AttachedAndDetachedRawAndGzipBothOrders) {
    test::TempFolder dir;
    const auto values = ramp();
    for (bool detached : {false, true})
        for (bool gz : {false, true})
            for (bool big : {false, true}) {
                const std::string tag =
                    std::string(detached ? "d" : "a") + (gz ? "g" : "r") + (big ? "b" : "l");
                SCOPED_TRACE(tag);
                std::string data = encode(values, big);
                if (gz) data = test::gzip(data);
                std::string path;
                if (detached) {
                    test::writeFile(dir.file(tag + ".data"), data);
                    path = dir.file(tag + ".nhdr");
                    test::writeFile(path,
                                    header("short", big ? "big" : "little", gz ? "gzip" : "raw",
                                           "data file: " + tag + ".data\n"));
                } else {
                    path = dir.file(tag + ".nrrd");
                    test::writeFile(path,
                                    header("short", big ? "big" : "little", gz ? "gz" : "raw") +
                                        "\n" + data);
                }
                auto source = openVolume(path);
                EXPECT_EQ(source->info().sourceType, VoxelType::Int16);
                EXPECT_EQ(source->info().sourceOrder, big ? ByteOrder::Big : ByteOrder::Little);
                EXPECT_EQ(source->info().spacing, (std::array<double, 3>{{0.5, 1.0, 2.5}}));
                EXPECT_EQ(readAll(*source), storedInt16(values));
                EXPECT_EQ(readAll(*source, 2), storedInt16(values)) << "slab size 2";
            }
}

TEST(NrrdReader, EveryTypeSpelling) {
    struct Case {
        const char* spelling;
        VoxelType type;
    };
    const Case cases[] = {
        {"uchar", VoxelType::UInt8},           {"unsigned char", VoxelType::UInt8},
        {"uint8", VoxelType::UInt8},           {"uint8_t", VoxelType::UInt8},
        {"signed char", VoxelType::Int8},      {"int8", VoxelType::Int8},
        {"int8_t", VoxelType::Int8},           {"short", VoxelType::Int16},
        {"short int", VoxelType::Int16},       {"signed short", VoxelType::Int16},
        {"int16", VoxelType::Int16},           {"ushort", VoxelType::UInt16},
        {"unsigned short", VoxelType::UInt16}, {"uint16", VoxelType::UInt16},
        {"int", VoxelType::Int32},             {"unsigned int", VoxelType::UInt32},
        {"longlong", VoxelType::Int64},        {"signed long long int", VoxelType::Int64},
        {"ulonglong", VoxelType::UInt64},      {"unsigned long long", VoxelType::UInt64},
        {"uint64_t", VoxelType::UInt64},       {"float", VoxelType::Float32},
        {"double", VoxelType::Float64}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.spelling);
        NrrdHeader h = parseNrrdHeader(header(c.spelling, "little", "raw") + "\n", "x.nrrd");
        EXPECT_EQ(toString(h.type), std::string(toString(c.type)));
    }
}

TEST(NrrdReader, EachTypeConvertsToStoredValues) {
    test::TempFolder dir;
    std::vector<std::uint8_t> u8(N);
    std::vector<std::int8_t> i8(N);
    std::vector<std::uint16_t> u16(N);
    std::vector<float> f(N);
    for (std::int64_t i = 0; i < N; ++i) {
        u8[std::size_t(i)] = std::uint8_t(i * 7 % 256);
        i8[std::size_t(i)] = std::int8_t(i * 7 % 256 - 128);
        u16[std::size_t(i)] = std::uint16_t(i * 1031 % 65536);
        f[std::size_t(i)] = float(i) * 0.25f - 3.0f;
    }
    auto check = [&](const std::string& type, const std::string& bytes,
                     const std::vector<std::uint16_t>& want) {
        SCOPED_TRACE(type);
        const std::string path = dir.file(type + ".nrrd");
        test::writeFile(path, header(type, "big", "raw") + "\n" + bytes);
        auto source = openVolume(path);
        EXPECT_EQ(readAll(*source), want);
    };
    check("uint8", encode(u8, true), std::vector<std::uint16_t>(u8.begin(), u8.end()));
    std::vector<std::uint16_t> i8want;
    for (auto x : i8)
        i8want.push_back(std::uint16_t(x + 128));
    check("int8", encode(i8, true), i8want);
    check("uint16", encode(u16, true), u16);
    std::vector<std::uint16_t> fwant;
    const double lo = -3.0, hi = double(N - 1) * 0.25 - 3.0;
    for (float x : f)
        fwant.push_back(std::uint16_t(std::lround((double(x) - lo) / (hi - lo) * 65535)));
    check("float", encode(f, true), fwant);
}

TEST(NrrdReader, SpaceDirectionsGiveSpacingAndDirections) {
    NrrdHeader h = parseNrrdHeader(
        "NRRD0005\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace: left-posterior-superior\n"
        "space directions: (0,0.5,0) (-2,0,0) (0,0,3)\nspace origin: (10,-20,30.5)\nencoding: "
        "raw\n\n",
        "dirs.nrrd");
    EXPECT_DOUBLE_EQ(h.spacing[0], 0.5);
    EXPECT_DOUBLE_EQ(h.spacing[1], 2.0);
    EXPECT_DOUBLE_EQ(h.spacing[2], 3.0);
    EXPECT_EQ(h.directions[0], (std::array<double, 3>{{0, 1, 0}}));
    EXPECT_EQ(h.directions[1], (std::array<double, 3>{{-1, 0, 0}}));
    EXPECT_EQ(h.origin, (std::array<double, 3>{{10, -20, 30.5}}));
    // The same axes given in right-anterior-superior come out in left-posterior-superior.
    NrrdHeader ras = parseNrrdHeader(
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nspace: RAS\n"
        "space directions: (1,0,0) (0,1,0) (0,0,1)\nspace origin: (1,2,3)\nencoding: raw\n\n",
        "ras.nrrd");
    EXPECT_EQ(ras.directions[0], (std::array<double, 3>{{-1, 0, 0}}));
    EXPECT_EQ(ras.directions[1], (std::array<double, 3>{{0, -1, 0}}));
    EXPECT_EQ(ras.origin, (std::array<double, 3>{{-1, -2, 3}}));
}

TEST(NrrdReader, FourDimensionsWithLeadingSizeOneAxis) {
    test::TempFolder dir;
    std::vector<std::uint8_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::uint8_t(i);
    const std::string path = dir.file("four.nrrd");
    test::writeFile(path,
                    "NRRD0004\ntype: uchar\ndimension: 4\nsizes: 1 6 4 5\nspacings: nan 0.5 1 2.5\n"
                    "encoding: raw\n\n" +
                        encode(v, false));
    auto source = openVolume(path);
    EXPECT_EQ(source->info().dims, (std::array<std::int64_t, 3>{{W, H, D}}));
    EXPECT_EQ(source->info().spacing, (std::array<double, 3>{{0.5, 1.0, 2.5}}));
    EXPECT_EQ(readAll(*source), std::vector<std::uint16_t>(v.begin(), v.end()));
}

TEST(NrrdReader, ByteSkipRawAndGzipAndFromTheEnd) {
    test::TempFolder dir;
    const auto values = ramp();
    const std::string data = encode(values, false);
    test::writeFile(dir.file("skip.raw"), std::string(17, 'j') + data);
    test::writeFile(dir.file("skip.nhdr"),
                    header("int16", "little", "raw", "byte skip: 17\ndata file: skip.raw\n"));
    EXPECT_EQ(readAll(*openVolume(dir.file("skip.nhdr"))), storedInt16(values));
    test::writeFile(dir.file("skipgz.raw.gz"), test::gzip(std::string(33, 'j') + data));
    test::writeFile(dir.file("skipgz.nhdr"),
                    header("int16", "little", "gzip", "byte skip: 33\ndatafile: skipgz.raw.gz\n"));
    EXPECT_EQ(readAll(*openVolume(dir.file("skipgz.nhdr"))), storedInt16(values));
    test::writeFile(dir.file("end.nrrd"), header("int16", "little", "raw", "byte skip: -1\n") +
                                              "\n" + std::string(5, 'x') + data);
    EXPECT_EQ(readAll(*openVolume(dir.file("end.nrrd"))), storedInt16(values));
}

TEST(NrrdReader, SvrKeysGiveKindMappingUnitNameAndLabels) {
    NrrdHeader h = parseNrrdHeader(
        header("uint16", "little", "raw",
               "svr_kind:=label\nsvr_rescale_slope:=0.5\nsvr_rescale_intercept:=-7\n"
               "svr_unit:=HU\nsvr_name:=head\nsvr_label_3:=Left|Hippocampus|10,20,30,40\n"
               "other_program:=whatever\n") +
            "\n",
        "keys.nrrd");
    EXPECT_TRUE(h.isLabel);
    EXPECT_DOUBLE_EQ(h.slope, 0.5);
    EXPECT_DOUBLE_EQ(h.intercept, -7);
    EXPECT_EQ(h.unit, "HU");
    EXPECT_EQ(h.name, "head");
    ASSERT_EQ(h.labels.size(), 1u);
    EXPECT_EQ(h.labels[0].value, 3);
    EXPECT_EQ(h.labels[0].name, "Left|Hippocampus");
    EXPECT_EQ(h.labels[0].rgba, (std::array<std::uint8_t, 4>{{10, 20, 30, 40}}));
}

TEST(NrrdReader, Int32LabelsWithinRangeAreAccepted) {
    test::TempFolder dir;
    std::vector<std::int32_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::int32_t(i * 500);
    const std::string path = dir.file("labels.nrrd");
    test::writeFile(path,
                    header("int", "little", "raw", "svr_kind:=label\n") + "\n" + encode(v, false));
    auto got = readAll(*openVolume(path));
    for (std::int64_t i = 0; i < N; ++i)
        EXPECT_EQ(got[std::size_t(i)], std::uint16_t(v[std::size_t(i)]));
    // As a scalar volume the same file spans 0..59500: stored exactly, as v - 0.
    OpenOptions scalar;
    scalar.kind = VolumeKind::Scalar;
    auto source = openVolume(path, scalar);
    EXPECT_EQ(source->info().sourceType, VoxelType::Int32);
    EXPECT_EQ(readAll(*source), got);
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(59500), 59500.0);
}

// A last axis of volumes (time, a list): --frame picks one, attached or detached, raw or gzip,
// and with 'byte skip: -1' (the whole series at the file's end).
TEST(NrrdReader, ASeriesAlongTheLastAxisNeedsAFrameAndReadsThatVolume) {
    test::TempFolder dir;
    std::vector<std::int16_t> v(std::size_t(N) * 3);
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = std::int16_t(i * 211 % 50000 - 25000);
    const std::string fields =
        "NRRD0004\ntype: short\ndimension: 4\nsizes: 6 4 5 3\nendian: big\n"
        "kinds: domain domain domain time\n"
        "space directions: (0.5,0,0) (0,1,0) (0,0,2.5) none\n";
    const std::string data = encode(v, true);
    test::writeFile(dir.file("raw.nrrd"), fields + "encoding: raw\n\n" + data);
    test::writeFile(dir.file("gz.nrrd"), fields + "encoding: gzip\n\n" + test::gzip(data));
    test::writeFile(dir.file("tail.raw"), std::string(77, 'x') + data);
    test::writeFile(dir.file("tail.nhdr"),
                    fields + "encoding: raw\nbyte skip: -1\ndata file: tail.raw\n");
    for (const char* name : {"raw.nrrd", "gz.nrrd", "tail.nhdr"}) {
        SCOPED_TRACE(name);
        EXPECT_THROW(openVolume(dir.file(name)), Error);
        for (std::int64_t f : {2, 0, 1}) {
            OpenOptions o;
            o.frame = f;
            auto source = openVolume(dir.file(name), o);
            EXPECT_EQ(source->info().dims, (std::array<std::int64_t, 3>{{W, H, D}}));
            EXPECT_EQ(source->info().spacing, (std::array<double, 3>{{0.5, 1.0, 2.5}}));
            EXPECT_EQ(readAll(*source),
                      storedInt16(std::vector<std::int16_t>(v.begin() + f * N,
                                                            v.begin() + (f + 1) * N)))
                << "frame " << f;
        }
    }
}

TEST(NrrdReader, SeveralValuesPerVoxelAreRefusedNamingTheirKindOnAnyAxis) {
    test::TempFolder dir;
    const struct {
        const char* name;
        const char* fields;
        const char* refusal;
    } cases[] = {
        {"rgb.nrrd", "dimension: 4\nsizes: 3 6 4 5\nkinds: RGB-color domain domain domain\n",
         "3 values per voxel (kinds: RGB-color)"},
        {"rgb2d.nrrd", "dimension: 3\nsizes: 4 6 4\nkinds: RGBA-color space space\n",
         "4 values per voxel (kinds: RGBA-color)"},
        {"last.nrrd", "dimension: 4\nsizes: 6 4 5 3\nkinds: domain domain domain 3-vector\n",
         "3 values per voxel (kinds: 3-vector)"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.name);
        test::writeFile(dir.file(c.name), std::string("NRRD0004\ntype: uint8\n") + c.fields +
                                              "encoding: raw\n\n" +
                                              std::string(std::size_t(N) * 4, '\0'));
        try {
            openVolume(dir.file(c.name));
            ADD_FAILURE() << "opened";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(c.refusal), std::string::npos) << e.what();
        }
    }
}

// The header parser refuses a side beyond kMaxVolumeSide as it reads the sizes, so nothing that
// multiplies them (a voxel count, a frame's bytes) can overflow. The first case is what the
// fuzzer found (fuzz_nrrd_header: signed overflow in 65536 * 1555555555555555); in the 4-D one
// the overflowed product used to give a wrong error about the frames.
TEST(NrrdReader, SizesBeyondTheLargestSideAreRefusedAsTheHeaderIsRead) {
    const struct {
        const char* fields;
        const char* refusal;
    } cases[] = {
        {"dimension: 3\nsizes: 65536 1555555555555555 1\n",
         "'sizes' gives 1555555555555555 voxels along axis 1; svr reads at most 65536 a side"},
        {"dimension: 4\nsizes: 65536 1555555555555555 1 3\n", "along axis 1"},
        {"dimension: 4\nsizes: 1 2 3 65537\n", "'sizes' gives 65537 voxels along axis 3"},
        {"dimension: 2\nsizes: 9223372036854775807 2\n", "along axis 0"},
    };
    for (const auto& c : cases) {
        SCOPED_TRACE(c.fields);
        try {
            parseNrrdHeader(std::string("NRRD0004\ntype: uint8\n") + c.fields + "encoding: raw\n\n",
                            "big.nrrd");
            ADD_FAILURE() << "parsed";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(c.refusal), std::string::npos) << e.what();
        }
    }
    // The largest side itself is read.
    const NrrdHeader h = parseNrrdHeader(
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 65536 1 2\nencoding: raw\n\n", "side.nrrd");
    EXPECT_EQ(h.dims[0], 65536);
}

// A frame so far along that its offset would wrap past 2^64 is an error, not a read elsewhere.
TEST(NrrdReader, AFrameBeyondAnyFileIsRefused) {
    test::TempFolder dir;
    test::writeFile(dir.file("wrap.nrrd"), "NRRD0004\ntype: uint16\ndimension: 4\n"
                                           "sizes: 2 1 1 4611686018427387903\nendian: little\n"
                                           "encoding: raw\n\n" +
                                               std::string(4, '\1'));
    OpenOptions o;
    o.frame = 4611686018427387902;
    try {
        openVolume(dir.file("wrap.nrrd"), o);
        ADD_FAILURE() << "opened";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("lies beyond the end of any file"), std::string::npos)
            << e.what();
    }
}

// A 2-D image is a volume of one slice, its normal the cross product of its two directions.
TEST(NrrdReader, ATwoDimensionalImageIsOneSlice) {
    test::TempFolder dir;
    std::vector<std::uint8_t> v(std::size_t(W * H));
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = std::uint8_t(i * 5);
    test::writeFile(dir.file("slice.nrrd"),
                    "NRRD0004\ntype: uint8\ndimension: 2\nsizes: 6 4\n"
                    "space: left-posterior-superior\nspace directions: (0.5,0,0) (0,0,0.25)\n"
                    "encoding: raw\n\n" +
                        encode(v, false));
    auto source = openVolume(dir.file("slice.nrrd"));
    const VolumeInfo& info = source->info();
    EXPECT_EQ(info.dims, (std::array<std::int64_t, 3>{{W, H, 1}}));
    EXPECT_DOUBLE_EQ(info.spacing[0], 0.5);
    EXPECT_DOUBLE_EQ(info.spacing[1], 0.25);
    EXPECT_EQ(info.directions[2], (std::array<double, 3>{{0.0, -1.0, 0.0}})); // x × z = -y
    EXPECT_EQ(readAll(*source), std::vector<std::uint16_t>(v.begin(), v.end()));
}

TEST(NrrdReader, WindowsLineEndingsAreAccepted) {
    test::TempFolder dir;
    std::vector<std::uint8_t> v(N, 9);
    const std::string path = dir.file("crlf.nrrd");
    test::writeFile(
        path, "NRRD0004\r\ntype: uint8\r\ndimension: 3\r\nsizes: 6 4 5\r\nencoding: raw\r\n\r\n" +
                  encode(v, false));
    EXPECT_EQ(readAll(*openVolume(path)), std::vector<std::uint16_t>(std::size_t(N), 9));
}

} // namespace
} // namespace svr
