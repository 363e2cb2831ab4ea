// What the benchmarks share: the median and percentiles of repeated measurements, and the
// seeded random orbit views the GPU and session benchmarks render.
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include "render/renderer.h"

namespace svr::bench {

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// The value at fraction p (0..1) of the sorted measurements.
inline double percentile(std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[std::min(v.size() - 1, std::size_t(p * double(v.size() - 1) + 0.5))];
}

// Orbit views from a fixed seed: azimuth 0-360 degrees, elevation +-60, distance 0.8-1.3 times
// the framing distance.
inline std::vector<View> randomOrbitViews(const VolumeInfo& volume, int count, int width, int height) {
    std::mt19937 rng(2026);
    std::uniform_real_distribution<float> azimuth(0.f, 360.f), elevation(-60.f, 60.f), distance(0.8f, 1.3f);
    std::vector<View> views;
    for (int i = 0; i < count; ++i) {
        View v = orbitView(volume, azimuth(rng), elevation(rng), distance(rng));
        v.width = width;
        v.height = height;
        views.push_back(v);
    }
    return views;
}

} // namespace svr::bench
