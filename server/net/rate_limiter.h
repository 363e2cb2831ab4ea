// Requests per client address (SPEC §7 "request rate"): a token bucket per address, refilled at
// `rate` per second up to `burst`, so a script that renders in a loop or a client stuck
// reconnecting gets 429 with the seconds to wait, and everyone else is not slowed by it.
// Thread-safe; the table of addresses is bounded (full buckets are the first to go).
#pragma once

#include <chrono>
#include <mutex>
#include <string>
#include <unordered_map>

namespace svr::net {

class RateLimiter {
public:
    using Clock = std::chrono::steady_clock;

    // rate 0: no limit. burst: requests a quiet client may send at once.
    RateLimiter(double rate, double burst) : mRate(rate), mBurst(burst) {}

    // Takes one request's token for `client`; returns 0 when allowed, else the whole seconds
    // (at least 1) until a token is there again (for Retry-After).
    int take(const std::string& client, Clock::time_point now = Clock::now());

    bool enabled() const { return mRate > 0; }

private:
    struct Bucket {
        double tokens;
        Clock::time_point last;
    };
    void prune(Clock::time_point now);

    static constexpr std::size_t kMaxClients = 65536;
    const double mRate, mBurst;
    std::mutex mMutex;
    std::unordered_map<std::string, Bucket> mBuckets;
};

} // namespace svr::net
