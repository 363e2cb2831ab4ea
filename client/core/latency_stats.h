// Summaries of measured samples (latencies in ms, frame sizes): count, mean, min, max and
// nearest-rank percentiles, the definition load-test reports use: the p-th percentile of n
// sorted samples x(1) <= ... <= x(n) is x(k) with k = ceil(p/100 * n) (k = 1 for p = 0), so it is
// always a measured value and p100 is the maximum.
#pragma once

#include <cstddef>
#include <vector>

#include <nlohmann/json.hpp>

namespace svr::client {

// Nearest rank of `p` (0..100) in `samples` (need not be sorted); 0 for no samples.
double percentile(std::vector<double> samples, double p);

struct SampleSummary {
    std::size_t count = 0;
    double mean = 0, min = 0, max = 0;
    double p50 = 0, p95 = 0, p99 = 0;
};

SampleSummary summarize(std::vector<double> samples);
// {"count", "mean", "min", "p50", "p95", "p99", "max"}; all zero for no samples.
nlohmann::json toJson(const SampleSummary& s);

} // namespace svr::client
