// PNG round trip, PNG rejection of bad files, JPEG encoding that decodes to the same picture,
// JPEG decoding (the clients') and its rejection of what is not a JPEG.
#include <gtest/gtest.h>

#include <turbojpeg.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>

#include <sys/mman.h>
#include <unistd.h>

#include "core/error.h"
#include "image/image.h"
#include "render/yuv.h"

namespace svr {
namespace {

std::vector<std::uint8_t> gradient(int w, int h) {
    std::vector<std::uint8_t> p(std::size_t(w) * h * 4);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            std::uint8_t* q = &p[std::size_t(4 * (y * w + x))];
            q[0] = std::uint8_t(x * 255 / (w - 1));
            q[1] = std::uint8_t(y * 255 / (h - 1));
            q[2] = std::uint8_t((x + y) % 256);
            q[3] = std::uint8_t(255 - x);
        }
    return p;
}

TEST(Png, RoundTripIsExact) {
    auto pixels = gradient(37, 23);
    std::string path = std::string(SVR_BINARY_DIR) + "/image_test_roundtrip.png";
    writePng(path, pixels.data(), 37, 23);
    Image8 back = readPng(path);
    EXPECT_EQ(back.width, 37);
    EXPECT_EQ(back.height, 23);
    EXPECT_EQ(back.rgba, pixels);
    std::remove(path.c_str());
}

TEST(Png, BadFilesAreErrors) {
    std::string path = std::string(SVR_BINARY_DIR) + "/image_test_bad.png";
    { std::ofstream(path) << "not a png at all"; }
    EXPECT_THROW(readPng(path), Error);
    auto bytes = encodePng(gradient(8, 8).data(), 8, 8);
    bytes.resize(bytes.size() / 2); // truncated
    EXPECT_THROW(decodePng(bytes.data(), bytes.size(), "half.png"), Error);
    EXPECT_THROW(readPng(path + ".missing"), Error);
    EXPECT_THROW(encodePng(nullptr, 0, 5), Error);
    std::remove(path.c_str());
}

// Decodes `jpeg`, checks its size (and subsampling when given), and returns the mean absolute
// difference from the RGB of `rgba` per channel.
double jpegError(const std::vector<std::uint8_t>& jpeg, const std::vector<std::uint8_t>& rgba, int w, int h,
                 int subsampling = -1) {
    tjhandle d = tjInitDecompress();
    int jw = 0, jh = 0, sub = 0, cs = 0;
    EXPECT_EQ(tjDecompressHeader3(d, jpeg.data(), jpeg.size(), &jw, &jh, &sub, &cs), 0);
    EXPECT_EQ(jw, w);
    EXPECT_EQ(jh, h);
    if (subsampling >= 0) {
        EXPECT_EQ(sub, subsampling);
    }
    std::vector<std::uint8_t> rgb(std::size_t(w) * h * 3);
    const bool decoded = tjDecompress2(d, jpeg.data(), jpeg.size(), rgb.data(), w, 0, h, TJPF_RGB, 0) == 0;
    tjDestroy(d);
    if (!decoded || jw != w || jh != h) return 1e9;
    double err = 0;
    for (int i = 0; i < w * h; ++i)
        for (int c = 0; c < 3; ++c) err += std::abs(int(rgb[std::size_t(3 * i + c)]) - int(rgba[std::size_t(4 * i + c)]));
    return err / (w * h * 3);
}

TEST(Jpeg, EncodesTheSamePicture) {
    int w = 64, h = 48;
    auto pixels = gradient(w, h);
    auto jpeg = encodeJpeg(pixels.data(), w, h, 90);
    ASSERT_GT(jpeg.size(), 100u);
    EXPECT_EQ(jpeg[0], 0xFF);
    EXPECT_EQ(jpeg[1], 0xD8);
    EXPECT_LT(jpegError(jpeg, pixels, w, h), 4.0);
    EXPECT_THROW(encodeJpeg(pixels.data(), w, h, 0), Error);
}

// A frame already in YCbCr 4:2:0 planes (render/yuv.h) encodes to the same picture, with odd
// sizes too.
TEST(Jpeg, EncodesFromYcbcrPlanes) {
    for (auto [w, h] : {std::pair{64, 48}, std::pair{37, 21}}) {
        auto pixels = gradient(w, h);
        std::vector<std::uint8_t> y(std::size_t(w) * h), cb(std::size_t((w + 1) / 2) * ((h + 1) / 2)), cr(cb.size());
        YuvPlanes planes{y.data(), cb.data(), cr.data(), w, h};
        for (int by = 0; by < (h + 1) / 2; ++by)
            for (int bx = 0; bx < (w + 1) / 2; ++bx) rgbaBlockToYuv420(pixels.data(), planes, bx, by);
        const std::uint8_t* p[3] = {y.data(), cb.data(), cr.data()};
        auto jpeg = encodeJpegFromYuv420(p, w, h, 90);
        EXPECT_LT(jpegError(jpeg, pixels, w, h, TJSAMP_420), 4.0) << w << "x" << h;
    }
    const std::uint8_t* none[3] = {nullptr, nullptr, nullptr};
    EXPECT_THROW(encodeJpegFromYuv420(none, 8, 8, 90), Error);
}

// libjpeg-turbo reads a 4:2:0 luma plane of even width and height. An odd-sized frame's planes,
// tightly packed, each end just before a page that cannot be read: the encoder must not touch
// it (before the fix it read the 22nd row of a 21-row plane and died here).
TEST(Jpeg, OddSizedPlanesAreNotReadPastTheirEnd) {
    const int w = 37, h = 21;
    const std::size_t page = std::size_t(sysconf(_SC_PAGESIZE));
    auto pixels = gradient(w, h);
    const std::size_t sizes[3] = {std::size_t(w) * h, std::size_t((w + 1) / 2) * ((h + 1) / 2),
                                  std::size_t((w + 1) / 2) * ((h + 1) / 2)};
    std::uint8_t* guarded[3];
    void* maps[3];
    for (int i = 0; i < 3; ++i) {
        maps[i] = mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        ASSERT_NE(maps[i], MAP_FAILED);
        ASSERT_EQ(mprotect(static_cast<std::uint8_t*>(maps[i]) + page, page, PROT_NONE), 0);
        guarded[i] = static_cast<std::uint8_t*>(maps[i]) + page - sizes[i];
    }
    YuvPlanes planes{guarded[0], guarded[1], guarded[2], w, h};
    for (int by = 0; by < (h + 1) / 2; ++by)
        for (int bx = 0; bx < (w + 1) / 2; ++bx) rgbaBlockToYuv420(pixels.data(), planes, bx, by);
    const std::uint8_t* p[3] = {guarded[0], guarded[1], guarded[2]};
    auto jpeg = encodeJpegFromYuv420(p, w, h, 90);
    EXPECT_LT(jpegError(jpeg, pixels, w, h, TJSAMP_420), 4.0);
    for (void* m : maps) munmap(m, 2 * page);
}

// decodeJpeg gives back the encoded picture (within JPEG's loss), opaque; other bytes and a
// cut-off JPEG are one-line errors.
TEST(Jpeg, DecodesWhatItEncodes) {
    const int w = 64, h = 48;
    auto pixels = gradient(w, h);
    auto jpeg = encodeJpeg(pixels.data(), w, h, 95);
    Image8 image = decodeJpeg(jpeg.data(), jpeg.size(), "frame");
    ASSERT_EQ(image.width, w);
    ASSERT_EQ(image.height, h);
    double error = 0;
    for (std::size_t i = 0; i < image.rgba.size(); i += 4) {
        for (int k = 0; k < 3; ++k) error += std::abs(int(image.rgba[i + k]) - int(pixels[i + k]));
        EXPECT_EQ(image.rgba[i + 3], 255);
    }
    EXPECT_LT(error / double(w * h * 3), 4.0);
    const std::vector<std::uint8_t> junk(100, 7);
    EXPECT_THROW(decodeJpeg(junk.data(), junk.size(), "frame"), Error);
    EXPECT_THROW(decodeJpeg(jpeg.data(), 2, "frame"), Error);
    EXPECT_THROW(decodeJpeg(jpeg.data(), jpeg.size() / 2, "frame"), Error);
}

} // namespace
} // namespace svr
