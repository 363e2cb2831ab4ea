// Statistics the benchmarks report: the median of repeated measurements.
#pragma once

#include <algorithm>
#include <vector>

namespace svr::bench {

inline double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

} // namespace svr::bench
