#include "volume/volume_stats.h"

#include <algorithm>

#include "core/progress.h"

namespace svr {

VolumeStats computeStats(VolumeSource& source, bool showProgress) {
    const VolumeInfo& info = source.info();
    VolumeStats stats;
    stats.histogram.assign(info.storedBits == 8 ? 256 : 65536, 0);
    source.rewind();
    const std::int64_t slab = std::max<std::int64_t>(1, (1 << 24) / std::max<std::int64_t>(1, info.sliceVoxels()));
    std::vector<std::uint16_t> buffer;
    std::unique_ptr<ProgressBar> bar;
    if (showProgress) bar = std::make_unique<ProgressBar>("stats", std::uint64_t(info.dims[2]), "slices");
    double sum = 0.0;
    for (std::int64_t z = 0; z < info.dims[2]; z += slab) {
        std::int64_t count = std::min(slab, info.dims[2] - z);
        buffer.resize(std::size_t(count * info.sliceVoxels()));
        source.readSlices(z, count, buffer.data());
        std::uint64_t* hist = stats.histogram.data();
        const std::size_t bins = stats.histogram.size();
        for (std::uint16_t v : buffer) ++hist[v < bins ? v : bins - 1];
        if (bar) bar->add(std::uint64_t(count));
    }
    if (bar) bar->finish();
    bool first = true;
    for (std::size_t v = 0; v < stats.histogram.size(); ++v) {
        if (!stats.histogram[v]) continue;
        if (first) stats.minStored = std::uint32_t(v);
        first = false;
        stats.maxStored = std::uint32_t(v);
        ++stats.distinctValues;
        sum += double(v) * double(stats.histogram[v]);
    }
    stats.mean = info.voxelCount() ? sum / double(info.voxelCount()) : 0.0;
    return stats;
}

std::vector<std::uint64_t> binHistogram(const VolumeStats& stats, int bins) {
    std::vector<std::uint64_t> out(std::size_t(std::max(1, bins)), 0);
    double span = double(stats.maxStored) - double(stats.minStored) + 1.0;
    for (std::uint32_t v = stats.minStored; v <= stats.maxStored && v < stats.histogram.size(); ++v) {
        std::size_t b = std::size_t((double(v - stats.minStored) / span) * double(out.size()));
        out[std::min(b, out.size() - 1)] += stats.histogram[v];
    }
    return out;
}

} // namespace svr
