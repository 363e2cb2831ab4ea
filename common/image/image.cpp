#include "image/image.h"

#include <algorithm>

#include <png.h>
#include <turbojpeg.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <memory>

#include <unistd.h>

#include "core/error.h"

namespace svr {

namespace {

constexpr int kMaxSide = 16384;

void checkSize(int width, int height, const std::string& what) {
    if (width < 1 || height < 1 || width > kMaxSide || height > kMaxSide)
        throw fileError(what, "image size " + std::to_string(width) + "x" + std::to_string(height) +
                                  " is outside 1..16384");
}

// libpng reports errors through longjmp; these callbacks turn them into a message and let the
// caller throw after setjmp returns.
struct PngError {
    char message[256] = "unknown libpng error";
};
void pngError(png_structp png, png_const_charp msg) {
    auto* e = static_cast<PngError*>(png_get_error_ptr(png));
    std::snprintf(e->message, sizeof e->message, "%s", msg);
    png_longjmp(png, 1);
}
void pngWarning(png_structp, png_const_charp) {}

void appendBytes(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(png));
    out->insert(out->end(), data, data + length);
}
void flushNothing(png_structp) {}

struct Reader {
    const std::uint8_t* data;
    std::size_t size, at;
};
void readBytes(png_structp png, png_bytep out, png_size_t length) {
    auto* r = static_cast<Reader*>(png_get_io_ptr(png));
    if (length > r->size - r->at) png_error(png, "file is truncated");
    std::memcpy(out, r->data + r->at, length);
    r->at += length;
}

} // namespace

std::vector<std::uint8_t> encodePng(const std::uint8_t* rgba, int width, int height) {
    checkSize(width, height, "png");
    std::vector<std::uint8_t> out;
    PngError err;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, nullptr);
        throw Error("png: out of memory");
    }
    std::vector<png_bytep> rows(static_cast<std::size_t>(height));
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw Error(std::string("png: ") + err.message);
    }
    png_set_write_fn(png, &out, appendBytes, flushNothing);
    png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), 8, PNG_COLOR_TYPE_RGBA,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 3); // frames are written often; size matters less than time
    for (int y = 0; y < height; ++y)
        rows[std::size_t(y)] = const_cast<png_bytep>(rgba + std::size_t(y) * std::size_t(width) * 4);
    png_set_rows(png, info, rows.data());
    png_write_png(png, info, PNG_TRANSFORM_IDENTITY, nullptr);
    png_destroy_write_struct(&png, &info);
    return out;
}

void writeFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes) {
    std::string tmp = path + ".tmp-" + std::to_string(::getpid());
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw fileError(path, "cannot write: " + errnoText());
        f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
        f.flush();
        if (!f) {
            std::remove(tmp.c_str());
            throw fileError(path, "write failed: " + errnoText());
        }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        std::string why = errnoText();
        std::remove(tmp.c_str());
        throw fileError(path, "cannot rename into place: " + why);
    }
}

void writePng(const std::string& path, const std::uint8_t* rgba, int width, int height) {
    writeFileAtomically(path, encodePng(rgba, width, height));
}

Image8 decodePng(const std::uint8_t* data, std::size_t size, const std::string& what) {
    if (size < 8 || png_sig_cmp(const_cast<png_bytep>(data), 0, 8) != 0)
        throw fileError(what, "not a PNG file");
    PngError err;
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &err, pngError, pngWarning);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, nullptr, nullptr);
        throw fileError(what, "out of memory");
    }
    Image8 image;
    std::vector<png_bytep> rows;
    Reader reader{data, size, 0};
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw fileError(what, std::string("bad PNG: ") + err.message);
    }
    png_set_read_fn(png, &reader, readBytes);
    png_set_user_limits(png, kMaxSide, kMaxSide);
    png_read_info(png, info);
    png_uint_32 w = png_get_image_width(png, info), h = png_get_image_height(png, info);
    int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
    if (depth == 16) png_set_strip_16(png);
    if (type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
    if (type == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
    if (type == PNG_COLOR_TYPE_GRAY || type == PNG_COLOR_TYPE_GRAY_ALPHA) png_set_gray_to_rgb(png);
    if (!(type & PNG_COLOR_MASK_ALPHA) && !png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_filler(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    image.width = int(w);
    image.height = int(h);
    image.rgba.resize(std::size_t(w) * h * 4);
    rows.resize(h);
    for (png_uint_32 y = 0; y < h; ++y) rows[y] = image.rgba.data() + std::size_t(y) * w * 4;
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return image;
}

Image8 readPng(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw fileError(path, "cannot open: " + errnoText());
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    return decodePng(bytes.data(), bytes.size(), path);
}

namespace {

// One compressor per thread, made on first use: tjInitCompress allocates, and a server encodes
// every frame.
tjhandle threadCompressor() {
    struct Handle {
        tjhandle h = tjInitCompress();
        ~Handle() {
            if (h) tjDestroy(h);
        }
    };
    thread_local Handle handle;
    if (!handle.h) throw Error("jpeg: cannot initialise libjpeg-turbo");
    return handle.h;
}

// One decompressor per thread, as for compression (a client decodes every frame).
tjhandle threadDecompressor() {
    struct Handle {
        tjhandle h = tjInitDecompress();
        ~Handle() {
            if (h) tjDestroy(h);
        }
    };
    thread_local Handle handle;
    if (!handle.h) throw Error("jpeg: cannot initialise libjpeg-turbo");
    return handle.h;
}

std::vector<std::uint8_t> takeJpeg(tjhandle handle, int rc, unsigned char* buffer, unsigned long size) {
    if (rc != 0) {
        std::string message = tjGetErrorStr2(handle);
        tjFree(buffer);
        throw Error("jpeg: " + message);
    }
    std::vector<std::uint8_t> out(buffer, buffer + size);
    tjFree(buffer);
    return out;
}

} // namespace

std::vector<std::uint8_t> encodeJpeg(const std::uint8_t* rgba, int width, int height, int quality) {
    checkSize(width, height, "jpeg");
    if (quality < 1 || quality > 100) throw Error("jpeg: quality must be 1..100");
    tjhandle handle = threadCompressor();
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    int rc = tjCompress2(handle, rgba, width, 0, height, TJPF_RGBA, &buffer, &size, TJSAMP_420,
                         quality, TJFLAG_FASTDCT);
    return takeJpeg(handle, rc, buffer, size);
}

std::vector<std::uint8_t> encodeJpegFromYuv420(const std::uint8_t* const planes[3], int width,
                                               int height, int quality) {
    checkSize(width, height, "jpeg");
    if (quality < 1 || quality > 100) throw Error("jpeg: quality must be 1..100");
    if (!planes[0] || !planes[1] || !planes[2]) throw Error("jpeg: a YCbCr frame needs three planes");
    tjhandle handle = threadCompressor();
    unsigned char* buffer = nullptr;
    unsigned long size = 0;
    const unsigned char* src[3] = {planes[0], planes[1], planes[2]};
    int strides[3] = {width, (width + 1) / 2, (width + 1) / 2};
    // libjpeg-turbo reads a 4:2:0 luma plane of even width and height (tjPlaneWidth/Height: whole
    // chroma samples): past the end of a tightly packed odd-sized one. Such a frame's luma goes
    // through a copy with its last column and row repeated; the chroma planes have their size.
    if ((width | height) & 1) {
        thread_local std::vector<unsigned char> padded;
        const int pw = width + (width & 1), ph = height + (height & 1);
        padded.resize(std::size_t(pw) * std::size_t(ph));
        for (int row = 0; row < ph; ++row) {
            const unsigned char* in = planes[0] + std::size_t(std::min(row, height - 1)) * std::size_t(width);
            unsigned char* out = padded.data() + std::size_t(row) * std::size_t(pw);
            std::memcpy(out, in, std::size_t(width));
            if (pw > width) out[width] = in[width - 1];
        }
        src[0] = padded.data();
        strides[0] = pw;
    }
    int rc = tjCompressFromYUVPlanes(handle, src, width, strides, height, TJSAMP_420, &buffer, &size,
                                     quality, TJFLAG_FASTDCT);
    return takeJpeg(handle, rc, buffer, size);
}

Image8 decodeJpeg(const std::uint8_t* data, std::size_t size, const std::string& what) {
    if (!data || size < 4 || size > std::size_t(std::numeric_limits<unsigned long>::max()))
        throw fileError(what, "not a JPEG (" + std::to_string(size) + " bytes)");
    tjhandle handle = threadDecompressor();
    int width = 0, height = 0, subsampling = 0, colourspace = 0;
    if (tjDecompressHeader3(handle, data, (unsigned long)size, &width, &height, &subsampling,
                            &colourspace) != 0)
        throw fileError(what, std::string("not a JPEG: ") + tjGetErrorStr2(handle));
    checkSize(width, height, what);
    Image8 image;
    image.width = width;
    image.height = height;
    image.rgba.resize(std::size_t(width) * std::size_t(height) * 4);
    if (tjDecompress2(handle, data, (unsigned long)size, image.rgba.data(), width, 0, height,
                      TJPF_RGBA, TJFLAG_FASTDCT) != 0)
        throw fileError(what, std::string("damaged JPEG: ") + tjGetErrorStr2(handle));
    return image;
}

void flipLeftRight(std::uint8_t* rgba, int width, int height) {
    for (int y = 0; y < height; ++y) {
        std::uint8_t* row = rgba + std::size_t(y) * std::size_t(width) * 4;
        for (int a = 0, b = width - 1; a < b; ++a, --b)
            std::swap_ranges(row + 4 * a, row + 4 * a + 4, row + 4 * b);
    }
}

} // namespace svr
