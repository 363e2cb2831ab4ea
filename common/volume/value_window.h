// The display window of scalar data: the range of values its foreground occupies, taken from
// the dataset's histogram. Relative transfer functions (presets "auto" and "mri") span it, so
// they fit data of any type and range (8-bit, 16-bit, float) the way a window chosen by eye
// would: the background (air, the noise floor of an MRI) falls below the window and the few
// brightest voxels (vessels, fat, artefacts) above it, instead of both stretching the ramp.
//
// The window's low end is Otsu's threshold between background and foreground (the split of the
// histogram that maximises the variance between the two classes), its high end the 99.5th
// percentile of the foreground.
#pragma once

#include <cstdint>
#include <vector>

#include "volume/volume_info.h"

namespace svr {

// The window in real units (mapping) for `histogram`, equal bins over stored values
// [minStored, maxStored]; unknown (lo >= hi) when the histogram holds fewer than two distinct
// bins or does not match the range.
ValueWindow foregroundWindow(const std::vector<std::uint64_t>& histogram, std::uint32_t minStored,
                             std::uint32_t maxStored, const ValueMapping& mapping);

} // namespace svr
