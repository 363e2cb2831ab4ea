// Statistics of a volume gathered in one streaming pass: range, histogram, distinct labels.
#pragma once

#include <cstdint>
#include <vector>

#include "volume/volume_source.h"

namespace svr {

struct VolumeStats {
    std::uint32_t minStored = 0;
    std::uint32_t maxStored = 0;
    double mean = 0.0; // of stored values
    // Histogram over all stored values: 256 bins for 8-bit data, 65536 for 16-bit.
    std::vector<std::uint64_t> histogram;
    std::uint32_t distinctValues = 0;
};

// Reads the whole source once (from z = 0, rewinding first), slab by slab.
VolumeStats computeStats(VolumeSource& source, bool showProgress = false);

// Histogram reduced to `bins` equal bins over [minStored, maxStored].
std::vector<std::uint64_t> binHistogram(const VolumeStats& stats, int bins);

} // namespace svr
