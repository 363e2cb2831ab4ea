// Colour science for the evaluation: sRGB-encoded colours to CIELAB (D65) and the CIEDE2000
// colour difference (Sharma, Wu & Dalal 2005, "The CIEDE2000 colour-difference formula").
#pragma once

namespace svr::eval {

struct Lab {
    double l = 0.0, a = 0.0, b = 0.0;
};

// r, g, b in [0, 1], sRGB-encoded (what an 8-bit image holds, divided by 255); values outside
// [0, 1] are clamped. White (1, 1, 1) gives L = 100, a = b = 0.
Lab srgbToLab(double r, double g, double b);

// CIEDE2000 with kL = kC = kH = 1. Symmetric, 0 for identical colours.
double ciede2000(const Lab& x, const Lab& y);

} // namespace svr::eval
