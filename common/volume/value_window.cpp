#include "volume/value_window.h"

#include <algorithm>
#include <cmath>

namespace svr {

ValueWindow foregroundWindow(const std::vector<std::uint64_t>& histogram, std::uint32_t minStored,
                             std::uint32_t maxStored, const ValueMapping& mapping) {
    const std::size_t bins = histogram.size();
    if (bins < 2 || maxStored <= minStored) return {};
    double total = 0.0, moment = 0.0;
    for (std::size_t b = 0; b < bins; ++b) {
        total += double(histogram[b]);
        moment += double(b) * double(histogram[b]);
    }
    if (!(total > 0.0)) return {};
    // Otsu: the threshold t (background: bins < t) of largest between-class variance.
    std::size_t threshold = 0;
    double best = -1.0, below = 0.0, belowMoment = 0.0;
    for (std::size_t t = 1; t < bins; ++t) {
        below += double(histogram[t - 1]);
        belowMoment += double(t - 1) * double(histogram[t - 1]);
        const double above = total - below;
        if (below <= 0.0 || above <= 0.0) continue;
        const double meanBelow = belowMoment / below, meanAbove = (moment - belowMoment) / above;
        const double between = below * above * (meanBelow - meanAbove) * (meanBelow - meanAbove);
        if (between > best) {
            best = between;
            threshold = t;
        }
    }
    if (threshold == 0) return {}; // one occupied bin: no foreground to tell apart
    double foreground = 0.0;
    for (std::size_t b = threshold; b < bins; ++b) foreground += double(histogram[b]);
    const double target = 0.995 * foreground;
    std::size_t top = bins - 1;
    double seen = 0.0;
    for (std::size_t b = threshold; b < bins; ++b) {
        seen += double(histogram[b]);
        if (seen >= target) {
            top = b;
            break;
        }
    }
    // Bin b spans stored values [min + b w, min + (b + 1) w), w = (max - min + 1) / bins.
    const double width = (double(maxStored) - double(minStored) + 1.0) / double(bins);
    const double lo = double(minStored) + double(threshold) * width;
    const double hi = std::min(double(maxStored), double(minStored) + double(top + 1) * width);
    double realLo = mapping.toReal(lo), realHi = mapping.toReal(hi);
    if (realLo > realHi) std::swap(realLo, realHi); // a negative slope
    if (!(realHi > realLo) || !std::isfinite(realLo) || !std::isfinite(realHi)) return {};
    return ValueWindow{realLo, realHi};
}

} // namespace svr
