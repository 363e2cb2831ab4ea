// The ray census behind the false-colour metric: for every pixel of a view, which transfer-
// function entries with non-zero opacity its ray meets in the level-0 data (the whole ray, no
// early termination), widened to the pixels within `radius` (a coarse voxel spans about tau
// pixels, and its colours come from that neighbourhood), and turned into colour cones.
//   labels  the set of labels met (a bit set per pixel, labels up to kMaxCensusLabels);
//   scalars the range [lo, hi] of the TF entries of every value met, transparent ones too:
//           the interpolated field passes through the values between neighbouring voxels, so
//           every opaque entry in [lo, hi] is a colour the ray can legitimately show.
#pragma once

#include <cstdint>
#include <vector>

#include "eval/false_colour.h"
#include "octree/brick_provider.h"
#include "render/renderer.h"

namespace svr::eval {

constexpr int kMaxCensusLabels = 4096;

struct CensusCones {
    std::vector<std::int32_t> coneOfPixel; // -1: nothing opaque within the radius
    std::vector<ColourCone> cones;
};

class RayCensus {
public:
    // Walks every pixel's ray once. `view` gives camera, size and TF (its method and tolerance
    // are ignored: the census always walks level 0). Label data with more than
    // kMaxCensusLabels TF entries is taken as scalar.
    static RayCensus take(BrickProvider& provider, const View& view, unsigned threads = 0);

    // The cones after widening each pixel's set to the pixels within `radius` (Chebyshev).
    CensusCones cones(int radius) const;

    int width() const { return mWidth; }
    int height() const { return mHeight; }
    bool labels() const { return mLabels; }

private:
    struct Span {
        std::int32_t lo, hi;
    };
    int mWidth = 0, mHeight = 0;
    bool mLabels = false;
    std::vector<TfEntry> mEntries;
    std::size_t mWords = 0;              // labels: 64-bit words per pixel
    std::vector<std::uint64_t> mSets;    // labels: entry bit sets, mWords per pixel
    std::vector<Span> mSpans;            // scalars: entry range per pixel (lo > hi: none)
};

} // namespace svr::eval
