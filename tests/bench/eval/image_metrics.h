// Image-error metrics of the evaluation (SPEC §9), each against a reference image of the same
// size: PSNR, SSIM, mean CIEDE2000 and silhouette error. Inputs are the renderer's two outputs:
// the 8-bit image composited over the background (rgba) and the premultiplied float
// accumulation without background (rgbaF, alpha = coverage).
#pragma once

#include <cstdint>

namespace svr::eval {

// PSNR in dB over the R, G, B channels of two 8-bit RGBA images (alpha ignored), peak 255, over
// every pixel. Identical images give kMaxPsnr rather than infinity, so CSV and charts stay finite.
constexpr double kMaxPsnr = 100.0;
double psnr(const std::uint8_t* test, const std::uint8_t* ref, int width, int height);

// Mean SSIM (Wang et al. 2004) on luminance Y = 0.299 R + 0.587 G + 0.114 B of the 8-bit
// images, an 11x11 Gaussian window with sigma 1.5, K1 = 0.01, K2 = 0.03, L = 255, averaged over
// the window positions that lie inside the image ("valid"). Images smaller than 11x11 are an
// svr::Error.
double ssim(const std::uint8_t* test, const std::uint8_t* ref, int width, int height);

// Mean CIEDE2000 between the 8-bit colours (as sRGB) over the footprint: pixels where either
// float image has alpha >= 1/255. `footprint` (optional) receives the pixel count. No
// footprint: 0.
double meanCiede2000(const std::uint8_t* test, const std::uint8_t* ref, const float* testF,
                     const float* refF, int width, int height, std::int64_t* footprint = nullptr);

// |{alpha_test > t} XOR {alpha_ref > t}| / max(1, |{alpha_ref > t}|) on the float images'
// alpha, t = 0.5 by default: 0 for the same silhouette, 1 for a silhouette drawn one whole
// reference-silhouette's worth wrong.
double silhouetteError(const float* testF, const float* refF, int width, int height,
                       float threshold = 0.5f);

} // namespace svr::eval
