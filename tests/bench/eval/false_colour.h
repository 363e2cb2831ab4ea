// False colours (SPEC §9): pixels whose colour no mix of the transfer function's colours along
// the ray explains. docs/EVALUATION.md, "False colour", gives the definition in full.
//
// Every colour the ray caster can produce is a front-to-back composite of TF colours c, each
// scaled by a lighting factor k >= 0 (ambient + diffuse) plus a white specular term s >= 0:
//     C = sum_i w_i (k_i c_i + s_i (1, 1, 1)),  w_i >= 0.
// So the premultiplied colours reachable from a set of TF colours G are exactly the convex cone
// spanned by G and white. A ColourCone is that cone; a pixel is false-coloured when its straight
// colour is more than a CIEDE2000 threshold away from the straight colour of its projection
// onto the cone of the TF colours its ray meets.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace svr::eval {

using Rgb = std::array<float, 3>;

class ColourCone {
public:
    ColourCone() : ColourCone(std::vector<Rgb>{}) {}
    // Colours with a negative component are an svr::Error; black adds nothing (it is the apex).
    explicit ColourCone(const std::vector<Rgb>& colours, bool withWhite = true);

    bool contains(const Rgb& p, float tolerance = 1e-5f) const;
    // The nearest point of the cone (Euclidean in RGB); p itself when inside.
    Rgb nearest(const Rgb& p) const;
    // The extreme rays (colours scaled to r + g + b = 1), counter-clockwise in chromaticity.
    const std::vector<Rgb>& rays() const { return mRays; }

private:
    std::vector<Rgb> mRays;
};

struct FalseColourOptions {
    double deltaE = 10.0;  // CIEDE2000 threshold
    float minAlpha = 0.1f; // pixels fainter than this show no colour to judge
};

struct FalseColourResult {
    std::int64_t falsePixels = 0;
    std::int64_t pixels = 0; // test pixels with alpha >= minAlpha
    double fraction = 0.0;   // falsePixels / max(1, pixels)
};

// testF: premultiplied RGBA floats, width * height * 4. coneOfPixel[i] indexes `cones` (the TF
// colours pixel i's ray meets; a negative index means none, which leaves white alone).
FalseColourResult falseColour(const float* testF, int width, int height,
                              const std::vector<std::int32_t>& coneOfPixel,
                              const std::vector<ColourCone>& cones,
                              const FalseColourOptions& options = {});

} // namespace svr::eval
