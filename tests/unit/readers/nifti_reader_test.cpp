// NIfTI-1: .nii and .nii.gz, both byte orders, every datatype, scl_slope/inter, pixdim,
// vox_offset, qform/sform orientation, .hdr/.img pairs, and MRIcron label siblings.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "readers/nifti_reader.h"
#include "readers/open_volume.h"
#include "test_files.h"

namespace svr {
namespace {

using test::encode;
using test::readAll;

constexpr std::int16_t W = 5, H = 6, D = 4;
constexpr std::int64_t N = W * H * D;

test::NiftiSpec spec(std::int16_t datatype, std::int16_t bitpix, bool big) {
    test::NiftiSpec s;
    s.dims[1] = W, s.dims[2] = H, s.dims[3] = D;
    s.datatype = datatype;
    s.bitpix = bitpix;
    s.pixdim[1] = 0.8f, s.pixdim[2] = -1.2f,
    s.pixdim[3] = 3.0f; // a negative pixdim is its absolute value
    s.bigEndian = big;
    return s;
}

template <typename T>
void checkDatatype(std::int16_t datatype, const std::vector<T>& values,
                   const std::vector<std::uint16_t>& want) {
    test::TempFolder dir;
    for (bool big : {false, true})
        for (bool gz : {false, true}) {
            SCOPED_TRACE(std::to_string(datatype) + (big ? " big" : " little") +
                         (gz ? " .nii.gz" : " .nii"));
            std::string bytes =
                test::niftiHeader(spec(datatype, std::int16_t(8 * sizeof(T)), big)) +
                encode(values, big);
            const std::string path =
                dir.file(std::string("v") + (big ? "b" : "l") + (gz ? ".nii.gz" : ".nii"));
            test::writeFile(path, gz ? test::gzip(bytes) : bytes);
            auto source = openVolume(path);
            const VolumeInfo& info = source->info();
            EXPECT_EQ(info.dims, (std::array<std::int64_t, 3>{{W, H, D}}));
            EXPECT_DOUBLE_EQ(info.spacing[0], double(0.8f));
            EXPECT_DOUBLE_EQ(info.spacing[1], double(1.2f));
            EXPECT_DOUBLE_EQ(info.spacing[2], 3.0);
            EXPECT_EQ(info.sourceOrder, big ? ByteOrder::Big : ByteOrder::Little);
            EXPECT_EQ(readAll(*source), want);
            EXPECT_EQ(readAll(*source, 3), want) << "slab size 3";
        }
}

TEST(NiftiReader, UInt8) {
    std::vector<std::uint8_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::uint8_t(i * 13 % 256);
    checkDatatype<std::uint8_t>(2, v, std::vector<std::uint16_t>(v.begin(), v.end()));
}

TEST(NiftiReader, Int8) {
    std::vector<std::int8_t> v(N);
    std::vector<std::uint16_t> want;
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::int8_t(i * 13 % 256 - 128);
    for (auto x : v)
        want.push_back(std::uint16_t(x + 128));
    checkDatatype<std::int8_t>(256, v, want);
}

TEST(NiftiReader, Int16) {
    std::vector<std::int16_t> v(N);
    std::vector<std::uint16_t> want;
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::int16_t(i * 541 % 65536 - 32768);
    for (auto x : v)
        want.push_back(std::uint16_t(x + 32768));
    checkDatatype<std::int16_t>(4, v, want);
}

TEST(NiftiReader, UInt16) {
    std::vector<std::uint16_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::uint16_t(i * 541 % 65536);
    checkDatatype<std::uint16_t>(512, v, v);
}

// A float datatype: each value stored at its place in the range [min, max] of 65535 steps.
template <typename T>
void checkFloatDatatype(std::int16_t datatype, const std::vector<T>& v) {
    const double lo = double(*std::min_element(v.begin(), v.end())),
                 hi = double(*std::max_element(v.begin(), v.end()));
    std::vector<std::uint16_t> want;
    for (T x : v)
        want.push_back(std::uint16_t(std::lround((double(x) - lo) / (hi - lo) * 65535)));
    checkDatatype<T>(datatype, v, want);
}

TEST(NiftiReader, Float32) {
    std::vector<float> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::sin(float(i)) * 100.0f;
    checkFloatDatatype<float>(16, v);
}

TEST(NiftiReader, Float64) {
    std::vector<double> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::cos(double(i)) * 1e5;
    checkFloatDatatype<double>(64, v);
}

TEST(NiftiReader, Int64ScalarsOfANarrowRangeAreStoredExactly) {
    std::vector<std::int64_t> v(N);
    std::vector<std::uint16_t> want;
    for (std::int64_t i = 0; i < N; ++i) {
        v[std::size_t(i)] = i % 5 == 0 ? 0 : 1000 + i % 3;
        want.push_back(std::uint16_t(v[std::size_t(i)]));
    }
    checkDatatype<std::int64_t>(1024, v, want); // a scalar: 0..1002 stored exactly
}

TEST(NiftiReader, SlopeAndInterceptAreHonoured) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(4, 16, false);
    s.sclSlope = 2.0f;
    s.sclInter = -1024.0f;
    std::vector<std::int16_t> v(N, 100);
    v[0] = -5;
    test::writeFile(dir.file("ct.nii"), test::niftiHeader(s) + encode(v, false));
    auto source = openVolume(dir.file("ct.nii"));
    auto stored = readAll(*source);
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(stored[1]), 2.0 * 100 - 1024);
    EXPECT_DOUBLE_EQ(source->info().mapping.toReal(stored[0]), 2.0 * -5 - 1024);
    // A slope of 0 means no scaling.
    s.sclSlope = 0.0f;
    test::writeFile(dir.file("plain.nii"), test::niftiHeader(s) + encode(v, false));
    auto plain = openVolume(dir.file("plain.nii"));
    EXPECT_DOUBLE_EQ(plain->info().mapping.toReal(stored[1]), 100.0);
}

TEST(NiftiReader, VoxOffsetBeyondTheHeaderIsHonoured) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(2, 8, false);
    s.voxOffset = 400;
    std::vector<std::uint8_t> v(N, 77);
    std::string bytes = test::niftiHeader(s) + encode(v, false);
    test::writeFile(dir.file("off.nii"), bytes);
    test::writeFile(dir.file("off.nii.gz"), test::gzip(bytes));
    EXPECT_EQ(readAll(*openVolume(dir.file("off.nii"))),
              std::vector<std::uint16_t>(std::size_t(N), 77));
    EXPECT_EQ(readAll(*openVolume(dir.file("off.nii.gz"))),
              std::vector<std::uint16_t>(std::size_t(N), 77));
}

TEST(NiftiReader, GzipFoundByMagicNotByName) {
    test::TempFolder dir;
    std::vector<std::uint8_t> v(N, 5);
    test::writeFile(dir.file("compressed.nii"),
                    test::gzip(test::niftiHeader(spec(2, 8, false)) + encode(v, false)));
    test::writeFile(dir.file("noext"),
                    test::gzip(test::niftiHeader(spec(2, 8, true)) + encode(v, true)));
    EXPECT_EQ(readAll(*openVolume(dir.file("compressed.nii"))),
              std::vector<std::uint16_t>(std::size_t(N), 5));
    EXPECT_EQ(readAll(*openVolume(dir.file("noext"))),
              std::vector<std::uint16_t>(std::size_t(N), 5));
}

TEST(NiftiReader, SformAndQformOrientation) {
    // sform: axis x along RAS +y, axis y along RAS -x; in LPS that is (0,-1,0) and (1,0,0).
    test::NiftiSpec s = spec(2, 8, false);
    s.sformCode = 1;
    s.srow[0][0] = 0, s.srow[0][1] = -2, s.srow[0][2] = 0, s.srow[0][3] = 10;
    s.srow[1][0] = 2, s.srow[1][1] = 0, s.srow[1][2] = 0, s.srow[1][3] = 20;
    s.srow[2][0] = 0, s.srow[2][1] = 0, s.srow[2][2] = 3, s.srow[2][3] = 30;
    NiftiHeader h = parseNiftiHeader(test::niftiHeader(s), "s.nii");
    EXPECT_EQ(h.directions[0], (std::array<double, 3>{{0, -1, 0}}));
    EXPECT_EQ(h.directions[1], (std::array<double, 3>{{1, 0, 0}}));
    EXPECT_EQ(h.directions[2], (std::array<double, 3>{{0, 0, 1}}));
    EXPECT_EQ(h.origin, (std::array<double, 3>{{-10, -20, 30}}));
    // qform: 180 degrees about z (b=c=0, d=1) maps RAS x to -x, i.e. LPS +x.
    test::NiftiSpec q = spec(2, 8, true);
    q.qformCode = 1;
    q.quatern[2] = 1.0f;
    q.pixdim[0] = -1.0f; // qfac flips the third axis
    NiftiHeader hq = parseNiftiHeader(test::niftiHeader(q), "q.nii");
    EXPECT_NEAR(hq.directions[0][0], 1.0, 1e-12);
    EXPECT_NEAR(hq.directions[1][1], 1.0, 1e-12);
    EXPECT_NEAR(hq.directions[2][2], -1.0, 1e-12);
}

TEST(NiftiReader, HdrImgPair) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(512, 16, true);
    s.magic = "ni1";
    s.voxOffset = 0;
    std::vector<std::uint16_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::uint16_t(i * 3);
    test::writeFile(dir.file("pair.hdr"), test::niftiHeader(s).substr(0, 348));
    test::writeFile(dir.file("pair.img"), encode(v, true));
    EXPECT_EQ(readAll(*openVolume(dir.file("pair.hdr"))), v);
}

TEST(NiftiReader, FourthDimensionOfOneIsAccepted) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(2, 8, false);
    s.dims[0] = 4;
    s.dims[4] = 1;
    test::writeFile(dir.file("t1.nii"), test::niftiHeader(s) + std::string(std::size_t(N), '\x02'));
    EXPECT_EQ(openVolume(dir.file("t1.nii"))->info().dims[2], D);
}

// A series (fMRI, a time-resolved CT): dim[4] volumes one after another; --frame picks one.
TEST(NiftiReader, ASeriesNeedsAFrameAndReadsThatVolume) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(512, 16, true);
    s.dims[0] = 5;
    s.dims[4] = 2;
    s.dims[5] = 2; // four volumes in all
    std::vector<std::uint16_t> v(std::size_t(N) * 4);
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = std::uint16_t(i * 97 % 65536);
    const std::string bytes = test::niftiHeader(s) + encode(v, true);
    test::writeFile(dir.file("series.nii"), bytes);
    test::writeFile(dir.file("series.nii.gz"), test::gzip(bytes));
    for (const char* name : {"series.nii", "series.nii.gz"}) {
        SCOPED_TRACE(name);
        try {
            openVolume(dir.file(name));
            ADD_FAILURE() << "a series opened without --frame";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("holds 4 volumes (a 4-D series); pick one with "
                                                 "--frame N (0..3)"),
                      std::string::npos)
                << e.what();
        }
        for (std::int64_t f : {0, 3, 1}) {
            OpenOptions o;
            o.frame = f;
            auto source = openVolume(dir.file(name), o);
            EXPECT_EQ(source->info().dims, (std::array<std::int64_t, 3>{{W, H, D}}));
            EXPECT_EQ(readAll(*source), std::vector<std::uint16_t>(v.begin() + f * N,
                                                                   v.begin() + (f + 1) * N))
                << "frame " << f;
        }
        OpenOptions past;
        past.frame = 4;
        EXPECT_THROW(openVolume(dir.file(name), past), Error);
    }
}

TEST(NiftiReader, ATwoDimensionalImageIsOneSlice) {
    test::TempFolder dir;
    test::NiftiSpec s = spec(2, 8, false);
    s.dims[0] = 2;
    s.dims[3] = 0; // unused at rank 2
    std::vector<std::uint8_t> v(std::size_t(W * H));
    for (std::size_t i = 0; i < v.size(); ++i)
        v[i] = std::uint8_t(i * 11);
    s.pixdim[3] = 0; // unused at rank 2
    test::writeFile(dir.file("slice.nii"), test::niftiHeader(s) + encode(v, false));
    auto source = openVolume(dir.file("slice.nii"));
    EXPECT_EQ(source->info().dims, (std::array<std::int64_t, 3>{{W, H, 1}}));
    EXPECT_EQ(source->info().spacing[2], 1.0);
    EXPECT_EQ(readAll(*source), std::vector<std::uint16_t>(v.begin(), v.end()));
    // An sform with the slice's column left zero: the normal of the two in-plane columns
    // (RAS: anterior × superior = right, +x; LPS -x).
    s.sformCode = 1;
    const float srow[3][4] = {{0, 0, 0, 0}, {0.5f, 0, 0, 0}, {0, 2, 0, 0}};
    std::memcpy(s.srow, srow, sizeof srow);
    test::writeFile(dir.file("flat.nii"), test::niftiHeader(s) + encode(v, false));
    const VolumeInfo flat = openVolume(dir.file("flat.nii"))->info();
    EXPECT_EQ(flat.directions[0], (std::array<double, 3>{{0.0, -1.0, 0.0}})); // RAS +y = LPS -y
    EXPECT_EQ(flat.directions[1], (std::array<double, 3>{{0.0, 0.0, 1.0}}));
    EXPECT_EQ(flat.directions[2], (std::array<double, 3>{{-1.0, 0.0, 0.0}})); // RAS +x = LPS -x
}

TEST(NiftiReader, MricronSiblingsMakeALabelAtlas) {
    test::TempFolder dir;
    std::vector<std::uint8_t> v(N);
    for (std::int64_t i = 0; i < N; ++i)
        v[std::size_t(i)] = std::uint8_t(i % 4);
    test::writeFile(dir.file("atlas.nii.gz"),
                    test::gzip(test::niftiHeader(spec(2, 8, false)) + encode(v, false)));
    test::writeFile(dir.file("atlas.nii.txt"),
                    "1 Precentral_L 2001\n2\tPrecentral_R 2002\n\n3 Frontal_Sup_L\n");
    std::string lut(768, '\0');
    lut[2] = char(200);       // red of label 2
    lut[256 + 2] = char(100); // green
    lut[512 + 2] = char(50);  // blue
    test::writeFile(dir.file("atlas.nii.lut"), lut);
    auto source = openVolume(dir.file("atlas.nii.gz"));
    const VolumeInfo& info = source->info();
    EXPECT_EQ(info.kind, VolumeKind::Label);
    ASSERT_EQ(info.labels.size(), 3u);
    EXPECT_EQ(info.labels[1].value, 2);
    EXPECT_EQ(info.labels[1].name, "Precentral_R");
    EXPECT_EQ(info.labels[1].rgba, (std::array<std::uint8_t, 4>{{200, 100, 50, 255}}));
    EXPECT_EQ(info.labels[2].name, "Frontal_Sup_L");
    EXPECT_EQ(readAll(*source), std::vector<std::uint16_t>(v.begin(), v.end()));
    // --kind scalar ignores the siblings.
    OpenOptions scalar;
    scalar.kind = VolumeKind::Scalar;
    auto plain = openVolume(dir.file("atlas.nii.gz"), scalar);
    EXPECT_EQ(plain->info().kind, VolumeKind::Scalar);
    EXPECT_TRUE(plain->info().labels.empty());
}

TEST(NiftiReader, NamesWithoutAColourTableGetDistinctPaletteColours) {
    test::TempFolder dir;
    test::writeFile(dir.file("atlas.nii"),
                    test::niftiHeader(spec(2, 8, false)) + std::string(std::size_t(N), '\x01'));
    test::writeFile(dir.file("atlas.nii.txt"), "1 Precentral_L\n2 Precentral_R\n3 Frontal_Sup_L\n");
    auto source = openVolume(dir.file("atlas.nii"));
    const std::vector<LabelInfo>& labels = source->info().labels;
    ASSERT_EQ(labels.size(), 3u);
    const std::array<std::uint8_t, 4> white{{255, 255, 255, 255}};
    for (const LabelInfo& l : labels) {
        EXPECT_NE(l.rgba, white) << l.name; // the colour the renderer draws, not a placeholder
        EXPECT_EQ(l.rgba, labelPaletteColor(l.value));
    }
    EXPECT_NE(labels[0].rgba, labels[1].rgba);
    EXPECT_NE(labels[1].rgba, labels[2].rgba);
}

TEST(NiftiReader, LutAloneMakesALabelVolume) {
    test::TempFolder dir;
    test::writeFile(dir.file("a.nii"),
                    test::niftiHeader(spec(2, 8, false)) + std::string(std::size_t(N), '\x01'));
    test::writeFile(dir.file("a.nii.lut"), std::string(768, '\x10'));
    auto source = openVolume(dir.file("a.nii"));
    EXPECT_EQ(source->info().kind, VolumeKind::Label);
    EXPECT_FALSE(source->info().labels.empty());
}

TEST(NiftiReader, TheLabelIntentMakesALabelVolumeInEitherByteOrder) {
    test::TempFolder dir;
    for (bool big : {false, true}) {
        test::NiftiSpec s = spec(4, 16, big); // int16
        std::vector<std::int16_t> values(std::size_t(N), 0);
        values[3] = 251 * 116 + 7;
        for (std::int16_t intent : {std::int16_t(0), std::int16_t(1002)}) {
            s.intentCode = intent;
            const std::string path = dir.file(std::string("i") + std::to_string(intent) + (big ? "b" : "l") + ".nii");
            test::writeFile(path, test::niftiHeader(s) + encode(values, big));
            auto source = openVolume(path);
            EXPECT_EQ(source->info().kind, intent == 1002 ? VolumeKind::Label : VolumeKind::Scalar)
                << intent << (big ? " big" : " little");
        }
    }
}

TEST(NiftiReader, BadSiblingFilesAreErrorsNamingThem) {
    test::TempFolder dir;
    test::writeFile(dir.file("b.nii"),
                    test::niftiHeader(spec(2, 8, false)) + std::string(std::size_t(N), '\x01'));
    test::writeFile(dir.file("b.nii.lut"), std::string(700, '\x10'));
    try {
        openVolume(dir.file("b.nii"));
        FAIL() << "expected svr::Error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("b.nii.lut"), std::string::npos) << e.what();
    }
    EXPECT_THROW(parseLabelNames("1 ok\nnot-a-number name\n", "names.txt"), Error);
    EXPECT_THROW(parseLabelNames("70000 big\n", "names.txt"), Error);
}

} // namespace
} // namespace svr
