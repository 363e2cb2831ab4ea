#include "client/core/latency_stats.h"

#include <algorithm>
#include <cmath>

namespace svr::client {

namespace {

double nearestRank(const std::vector<double>& sorted, double p) {
    if (sorted.empty()) return 0.0;
    p = std::clamp(p, 0.0, 100.0);
    const double rank = std::ceil(p / 100.0 * double(sorted.size()));
    const std::size_t k = std::max<std::size_t>(1, std::size_t(rank));
    return sorted[std::min(sorted.size(), k) - 1];
}

} // namespace

double percentile(std::vector<double> samples, double p) {
    std::sort(samples.begin(), samples.end());
    return nearestRank(samples, p);
}

SampleSummary summarize(std::vector<double> samples) {
    SampleSummary s;
    if (samples.empty()) return s;
    std::sort(samples.begin(), samples.end());
    s.count = samples.size();
    double sum = 0;
    for (double v : samples)
        sum += v;
    s.mean = sum / double(s.count);
    s.min = samples.front();
    s.max = samples.back();
    s.p50 = nearestRank(samples, 50);
    s.p95 = nearestRank(samples, 95);
    s.p99 = nearestRank(samples, 99);
    return s;
}

nlohmann::json toJson(const SampleSummary& s) {
    return {{"count", s.count}, {"mean", s.mean}, {"min", s.min}, {"p50", s.p50},
            {"p95", s.p95},     {"p99", s.p99},   {"max", s.max}};
}

} // namespace svr::client
