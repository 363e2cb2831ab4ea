// Image encoding for svr-render and the server: PNG write/read (libpng) and JPEG encoding
// (libjpeg-turbo) of 8-bit RGBA images, top row first, straight alpha.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace svr {

struct Image8 {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba; // width * height * 4
};

// Mirrors RGBA pixels left-right in place (the picture of a left-handed scanner frame as the
// patient is seen, render/patient_view.h).
void flipLeftRight(std::uint8_t* rgba, int width, int height);

// Encodes to PNG (RGBA, 8 bits per channel). Throws svr::Error on bad dimensions.
std::vector<std::uint8_t> encodePng(const std::uint8_t* rgba, int width, int height);
// Writes a file atomically (a temporary file beside it, renamed): a reader never sees half of
// it, and a failed write leaves what was there. svr::Error names the file on failure.
void writeFileAtomically(const std::string& path, const std::vector<std::uint8_t>& bytes);
// Writes a PNG file atomically.
void writePng(const std::string& path, const std::uint8_t* rgba, int width, int height);
// Reads any PNG (grey, palette, 16-bit, with or without alpha) as RGBA8; svr::Error naming the
// file for anything that is not a valid PNG or is larger than 16384 x 16384.
Image8 readPng(const std::string& path);
Image8 decodePng(const std::uint8_t* data, std::size_t size, const std::string& what);

// Decodes a baseline or progressive JPEG to RGBA8 (alpha 255); svr::Error naming `what` for
// data that is not a JPEG or larger than 16384 x 16384.
Image8 decodeJpeg(const std::uint8_t* data, std::size_t size, const std::string& what);

// Encodes RGB from the RGBA pixels (alpha dropped) at quality 1..100.
std::vector<std::uint8_t> encodeJpeg(const std::uint8_t* rgba, int width, int height, int quality);
// Encodes a frame already in YCbCr 4:2:0 planes (render/yuv.h, FrameOutput Yuv420: Y is
// width x height, Cb and Cr ceil(width/2) x ceil(height/2), tightly packed): the colour
// conversion and chroma subsampling are skipped (an odd-sized frame's luma is copied once, padded
// to even, as libjpeg-turbo reads it).
std::vector<std::uint8_t> encodeJpegFromYuv420(const std::uint8_t* const planes[3], int width,
                                               int height, int quality);

} // namespace svr
