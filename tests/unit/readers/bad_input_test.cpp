// Bad input on disk: every case is an svr::Error whose one-line message names the file, and
// nothing is allocated from a header that was not checked first.
#include <gtest/gtest.h>
#include <unistd.h>

#include <functional>

#include "core/error.h"
#include "readers/nifti_reader.h"
#include "readers/nrrd_reader.h"
#include "readers/open_volume.h"
#include "test_files.h"

namespace svr {
namespace {

using test::encode;
using test::readAll;

// Opens and reads the whole file; expects svr::Error mentioning `name` (and `words` if given).
void expectError(const std::string& path, const std::string& name, const std::string& words = "",
                 const OpenOptions& options = {}) {
    SCOPED_TRACE(path);
    try {
        auto source = openVolume(path, options);
        readAll(*source, 1);
        FAIL() << "no error for " << path;
    } catch (const Error& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find(name), std::string::npos) << message;
        if (!words.empty()) {
            EXPECT_NE(message.find(words), std::string::npos) << message;
        }
        EXPECT_EQ(message.find('\n'), std::string::npos) << "one line: " << message;
    }
}

std::string pseudoRandomBytes(std::size_t n, std::uint32_t seed) {
    std::string out(n, '\0');
    for (auto& c : out) {
        seed = seed * 1664525u + 1013904223u;
        c = char(seed >> 24);
    }
    return out;
}

const std::string kHeader =
    "NRRD0004\ntype: int16\ndimension: 3\nsizes: 6 4 5\nendian: little\nencoding: ";

std::string ramp16() {
    std::vector<std::int16_t> v(120);
    for (int i = 0; i < 120; ++i)
        v[std::size_t(i)] = std::int16_t(i * 100);
    return encode(v, false);
}

TEST(BadInput, TruncatedFiles) {
    test::TempFolder dir;
    test::writeFile(dir.file("short.nrrd"), kHeader + "raw\n\n" + ramp16().substr(0, 100));
    expectError(dir.file("short.nrrd"), "short.nrrd", "truncated");
    test::writeFile(dir.file("short.raw"), ramp16().substr(0, 239));
    OpenOptions raw;
    raw.rawDims = {{6, 4, 5}};
    raw.rawType = VoxelType::Int16;
    expectError(dir.file("short.raw"), "short.raw", "", raw);
    test::NiftiSpec s;
    s.dims[1] = 6, s.dims[2] = 4, s.dims[3] = 5;
    s.datatype = 4;
    test::writeFile(dir.file("short.nii"), test::niftiHeader(s) + ramp16().substr(0, 200));
    expectError(dir.file("short.nii"), "short.nii");
    test::writeFile(dir.file("header.nii"), test::niftiHeader(s).substr(0, 200));
    expectError(dir.file("header.nii"), "header.nii");
    test::writeFile(dir.file("empty.nrrd"), "");
    expectError(dir.file("empty.nrrd"), "empty.nrrd");
}

TEST(BadInput, HeadersThatLieAboutTheSize) {
    test::TempFolder dir;
    // 4 GB of voxels claimed by a file of a few hundred bytes: refused before any allocation.
    test::writeFile(
        dir.file("lie.nrrd"),
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2000 2000 1000\nencoding: raw\n\n" + ramp16());
    expectError(dir.file("lie.nrrd"), "lie.nrrd", "bytes");
    test::writeFile(dir.file("lie-gz.nrrd"),
                    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 60000 60000 100\n"
                    "encoding: gzip\n\n" +
                        test::gzip(ramp16()));
    expectError(dir.file("lie-gz.nrrd"), "lie-gz.nrrd", "gzip");
    test::NiftiSpec s;
    s.dims[1] = 30000, s.dims[2] = 30000, s.dims[3] = 30000;
    test::writeFile(dir.file("lie.nii.gz"), test::gzip(test::niftiHeader(s) + ramp16()));
    expectError(dir.file("lie.nii.gz"), "lie.nii.gz");
    s.dims[1] = 6, s.dims[2] = 4, s.dims[3] = 5;
    s.voxOffset = 1e6f;
    test::writeFile(dir.file("offset.nii"), test::niftiHeader(s).substr(0, 352) + ramp16());
    expectError(dir.file("offset.nii"), "offset.nii", "vox_offset");
}

TEST(BadInput, UnknownTypes) {
    test::TempFolder dir;
    test::writeFile(dir.file("block.nrrd"), "NRRD0004\ntype: block\nblock size: 8\ndimension: 3\n"
                                            "sizes: 1 1 1\nencoding: raw\n\n12345678");
    expectError(dir.file("block.nrrd"), "block.nrrd", "block");
    test::writeFile(dir.file("banana.nrrd"),
                    "NRRD0004\ntype: banana\ndimension: 3\nsizes: 1 1 1\nencoding: raw\n\nx");
    expectError(dir.file("banana.nrrd"), "banana.nrrd", "banana");
    test::NiftiSpec s;
    s.datatype = 128; // RGB24: three values per voxel
    s.bitpix = 24;
    test::writeFile(dir.file("rgb.nii"), test::niftiHeader(s) + std::string(3, '\0'));
    expectError(dir.file("rgb.nii"), "rgb.nii", "datatype 128 (RGB)");
    s.datatype = 1792; // complex128
    s.bitpix = 128;
    test::writeFile(dir.file("c128.nii"), test::niftiHeader(s) + std::string(16, '\0'));
    expectError(dir.file("c128.nii"), "c128.nii", "datatype 1792 (complex128)");
    test::writeFile(dir.file("bz2.nrrd"),
                    "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 1 1 1\nencoding: bz2\n\nx");
    expectError(dir.file("bz2.nrrd"), "bz2.nrrd", "bz2");
}

TEST(BadInput, DataFilesMustStayInTheHeadersFolder) {
    test::TempFolder outer;
    const std::string inner = outer.file("inner");
    ASSERT_EQ(::mkdir(inner.c_str(), 0755), 0);
    const std::string data = ramp16();
    test::writeFile(outer.file("secret.raw"), data);
    test::writeFile(inner + "/ok.raw", data);
    auto nhdr = [&](const std::string& name, const std::string& dataFile) {
        test::writeFile(inner + "/" + name, kHeader + "raw\ndata file: " + dataFile + "\n");
        return inner + "/" + name;
    };
    expectError(nhdr("up.nhdr", "../secret.raw"), "up.nhdr", "outside");
    expectError(nhdr("updown.nhdr", "./sub/../../secret.raw"), "updown.nhdr", "outside");
    expectError(nhdr("abs.nhdr", outer.file("secret.raw")), "abs.nhdr", "outside");
    expectError(nhdr("etc.nhdr", "/etc/passwd"), "etc.nhdr", "outside");
    ASSERT_EQ(::symlink(outer.file("secret.raw").c_str(), (inner + "/link.raw").c_str()), 0);
    expectError(nhdr("link.nhdr", "link.raw"), "link.nhdr", "outside");
    expectError(nhdr("missing.nhdr", "nothere.raw"), "missing.nhdr", "not found");
    // Inside the folder is fine, absolute or relative.
    EXPECT_NO_THROW(readAll(*openVolume(nhdr("rel.nhdr", "ok.raw"))));
    EXPECT_NO_THROW(readAll(*openVolume(nhdr("absok.nhdr", inner + "/ok.raw"))));
}

TEST(BadInput, ZeroNegativeAndAbsurdDims) {
    test::TempFolder dir;
    for (const char* sizes : {"0 4 5", "6 -4 5", "6 4 70000", "99999999999999999999 1 1", "6 4"}) {
        SCOPED_TRACE(sizes);
        test::writeFile(dir.file("dims.nrrd"),
                        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: " + std::string(sizes) +
                            "\nencoding: raw\n\n" + std::string(200, 'x'));
        expectError(dir.file("dims.nrrd"), "dims.nrrd");
    }
    test::NiftiSpec s;
    s.dims[1] = 0;
    test::writeFile(dir.file("zero.nii"), test::niftiHeader(s));
    expectError(dir.file("zero.nii"), "zero.nii", "dim");
    s.dims[1] = -3;
    test::writeFile(dir.file("neg.nii"), test::niftiHeader(s));
    expectError(dir.file("neg.nii"), "neg.nii", "dim");
    s.dims[1] = 2;
    s.dims[0] = 9;
    test::writeFile(dir.file("rank.nii"), test::niftiHeader(s));
    expectError(dir.file("rank.nii"), "rank.nii", "dim[0]");
    s.dims[0] = 3;
    s.pixdim[2] = 0;
    test::writeFile(dir.file("pixdim.nii"), test::niftiHeader(s) + "xxxx");
    expectError(dir.file("pixdim.nii"), "pixdim.nii", "pixdim");
    OpenOptions raw;
    raw.rawDims = {{100000, 1, 1}};
    test::writeFile(dir.file("wide.raw"), std::string(100000, 'x'));
    expectError(dir.file("wide.raw"), "wide.raw", "dimension", raw);
}

TEST(BadInput, FilesThatAreNotVolumes) {
    test::TempFolder dir;
    test::writeFile(dir.file("random.nii"), pseudoRandomBytes(5000, 1));
    expectError(dir.file("random.nii"), "random.nii", "NIfTI");
    test::writeFile(dir.file("random.nii.gz"), pseudoRandomBytes(5000, 2));
    expectError(dir.file("random.nii.gz"), "random.nii.gz");
    test::writeFile(dir.file("text.nrrd"), "Dear reader,\nthis is a letter, not a volume.\n");
    expectError(dir.file("text.nrrd"), "text.nrrd", "NRRD");
    test::writeFile(dir.file("random.bin"), pseudoRandomBytes(5000, 3));
    expectError(dir.file("random.bin"), "random.bin", "--raw-dims");
    test::writeFile(dir.file("garbage.nrrd"), "NRRD0004\n" + pseudoRandomBytes(3000, 4));
    expectError(dir.file("garbage.nrrd"), "garbage.nrrd");
    test::writeFile(dir.file("analyze.hdr"),
                    test::niftiHeader(test::NiftiSpec{}).replace(344, 4, 4, '\0'));
    expectError(dir.file("analyze.hdr"), "analyze.hdr", "magic");
    test::NiftiSpec two;
    two.sizeofHdr = 540;
    test::writeFile(dir.file("two.nii"), test::niftiHeader(two));
    expectError(dir.file("two.nii"), "two.nii", "NIfTI-2");
    expectError(dir.path(), dir.path(), "directory");
    expectError(dir.file("absent.nrrd"), "absent.nrrd");
}

TEST(BadInput, CorruptAndShortGzip) {
    test::TempFolder dir;
    std::string data;
    for (int i = 0; i < 20000; ++i)
        data += char(i * 7 % 251);
    const std::string gz = test::gzip(data);
    const std::string header =
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 100 100 2\nencoding: gzip\n\n";
    std::string corrupt = gz;
    for (std::size_t i = 20; i < 60 && i < corrupt.size(); ++i)
        corrupt[i] = char(corrupt[i] ^ 0x5a);
    test::writeFile(dir.file("corrupt.nrrd"), header + corrupt);
    expectError(dir.file("corrupt.nrrd"), "corrupt.nrrd", "gzip");
    test::writeFile(dir.file("cut.nrrd"), header + gz.substr(0, gz.size() / 2));
    expectError(dir.file("cut.nrrd"), "cut.nrrd", "gzip");
    test::writeFile(dir.file("notgz.nrrd"), header + data);
    expectError(dir.file("notgz.nrrd"), "notgz.nrrd", "gzip");
    test::NiftiSpec s;
    s.dims[1] = 100, s.dims[2] = 100, s.dims[3] = 2;
    const std::string nii = test::gzip(test::niftiHeader(s) + data);
    test::writeFile(dir.file("cut.nii.gz"), nii.substr(0, nii.size() / 2));
    expectError(dir.file("cut.nii.gz"), "cut.nii.gz", "gzip");
}

TEST(BadInput, LabelsMustBeIntegersInRange) {
    test::TempFolder dir;
    std::vector<std::int16_t> v(120, 4);
    v[77] = -2;
    test::writeFile(dir.file("neg.nrrd"), kHeader + "raw\nsvr_kind:=label\n\n" + encode(v, false));
    expectError(dir.file("neg.nrrd"), "neg.nrrd", "label value -2");
    std::vector<float> f(120, 3.0f);
    f[5] = 2.5f;
    test::writeFile(dir.file("frac.nrrd"),
                    "NRRD0004\ntype: float\ndimension: 3\nsizes: 6 4 5\nendian: little\n"
                    "encoding: raw\nsvr_kind:=label\n\n" +
                        encode(f, false));
    expectError(dir.file("frac.nrrd"), "frac.nrrd", "label value 2.5");
    std::vector<std::uint32_t> big(120, 1);
    big[0] = 70000;
    test::writeFile(dir.file("big.nrrd"),
                    "NRRD0004\ntype: uint32\ndimension: 3\nsizes: 6 4 5\nendian: big\n"
                    "encoding: raw\nsvr_kind:=label\n\n" +
                        encode(big, true));
    expectError(dir.file("big.nrrd"), "big.nrrd", "70000");
}

TEST(BadInput, MalformedHeaderFields) {
    const char* bad[] = {
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspacings: 1 0 1\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace directions: (1,0) "
        "(0,1,0) (0,0,1)\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace directions: "
        "(0,0,0) (0,1,0) (0,0,1)\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nsizes: 2 2 2\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nfrobnicate: yes\n\n",
        "NRRD0004\ntype: uint16\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: "
        "raw\nsvr_label_x:=a|1,2,3,4\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: "
        "raw\nsvr_label_1:=a|1,2,300,4\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: part%03d.raw "
        "1 3 1\n\n",
        "NRRD0004\ntype: uint8\ndimension: 5\nsizes: 2 2 2 1 1\nencoding: raw\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: gzip\nbyte skip: -1\n\n",
        "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nspace: sideways\n\n",
        "NRRD0009\ntype: uint8\n\n",
    };
    for (const char* text : bad) {
        SCOPED_TRACE(text);
        try {
            parseNrrdHeader(text, "fields.nrrd");
            FAIL() << "accepted";
        } catch (const Error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("fields.nrrd: ", 0), 0u) << e.what();
        }
    }
}

TEST(BadInput, ParsersSurviveEveryPrefixOfAHeader) {
    // A cheap stand-in for fuzzing: every truncation is either parsed or an svr::Error.
    const std::string nrrd =
        "NRRD0004\ntype: short\ndimension: 3\nsizes: 6 4 5\nspace: RAS\n"
        "space directions: (1,0,0) (0,2,0) (0,0,3)\nendian: big\nencoding: gzip\n"
        "svr_label_2:=x|1,2,3,4\n\n";
    for (std::size_t n = 0; n <= nrrd.size(); ++n) {
        try {
            parseNrrdHeader(std::string_view(nrrd).substr(0, n), "p.nrrd");
        } catch (const Error&) {
        }
    }
    test::NiftiSpec s;
    s.dims[1] = s.dims[2] = s.dims[3] = 4;
    const std::string nii = test::niftiHeader(s);
    for (std::size_t n = 0; n <= nii.size(); ++n) {
        try {
            parseNiftiHeader(std::string_view(nii).substr(0, n), "p.nii");
            EXPECT_GE(n, kNiftiHeaderBytes);
        } catch (const Error&) {
        }
    }
}

TEST(BadInput, MutatedFilesGiveDataOrSvrErrors) {
    // Deterministic byte flips over valid files: each open and full read either works or throws
    // svr::Error; anything else (a crash, bad_alloc, another exception) fails the test.
    test::TempFolder dir;
    std::vector<std::int16_t> v(120);
    for (int i = 0; i < 120; ++i)
        v[std::size_t(i)] = std::int16_t(i * 50 - 3000);
    test::NiftiSpec s;
    s.dims[1] = 6, s.dims[2] = 4, s.dims[3] = 5;
    s.datatype = 4;
    s.sclSlope = 1;
    s.sformCode = 1;
    s.srow[0][0] = s.srow[1][1] = s.srow[2][2] = 1;
    const std::string nii = test::niftiHeader(s) + encode(v, false);
    const std::string nrrd = "NRRD0004\ntype: int16\ndimension: 3\nsizes: 6 4 5\nspacings: 1 1 2\n"
                             "endian: little\nencoding: gzip\nsvr_label_3:=a|1,2,3,4\n\n" +
                             test::gzip(encode(v, false));
    struct Sample {
        std::string name;
        std::string bytes;
    };
    const Sample samples[] = {{"m.nii", nii}, {"m.nii.gz", test::gzip(nii)}, {"m.nrrd", nrrd}};
    std::uint32_t seed = 12345;
    auto next = [&seed] { return seed = seed * 1664525u + 1013904223u; };
    int opened = 0, refused = 0;
    for (const Sample& sample : samples) {
        for (int round = 0; round < 150; ++round) {
            std::string bytes = sample.bytes;
            const int flips = 1 + int(next() % 4);
            for (int f = 0; f < flips; ++f) {
                // Mostly inside the header, where a wrong value changes what is read.
                std::size_t at = next() % 4 ? next() % std::min<std::size_t>(bytes.size(), 352)
                                            : next() % bytes.size();
                bytes[at] = char(next() >> 24);
            }
            const std::string path = dir.file(sample.name);
            test::writeFile(path, bytes);
            try {
                auto source = openVolume(path);
                readAll(*source, 2);
                ++opened;
            } catch (const Error& e) {
                EXPECT_NE(std::string(e.what()).find(sample.name), std::string::npos) << e.what();
                ++refused;
            }
        }
    }
    EXPECT_GT(refused, 0);
    EXPECT_GT(opened, 0);
}

} // namespace
} // namespace svr
