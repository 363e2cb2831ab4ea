#include "net/rate_limiter.h"

#include <algorithm>
#include <cmath>

namespace svr::net {

int RateLimiter::take(const std::string& client, Clock::time_point now) {
    if (mRate <= 0) return 0;
    std::lock_guard<std::mutex> lock(mMutex);
    auto found = mBuckets.find(client);
    if (found == mBuckets.end()) {
        if (mBuckets.size() >= kMaxClients) prune(now);
        found = mBuckets.emplace(client, Bucket{mBurst, now}).first;
    }
    Bucket& b = found->second;
    const double elapsed = std::chrono::duration<double>(now - b.last).count();
    b.tokens = std::min(mBurst, b.tokens + std::max(0.0, elapsed) * mRate);
    b.last = now;
    if (b.tokens >= 1.0) {
        b.tokens -= 1.0;
        return 0;
    }
    return std::max(1, int(std::ceil((1.0 - b.tokens) / mRate)));
}

// Forgets the clients whose buckets have refilled (they lose nothing by it), and when every
// client is busy, all of them: a flood of addresses must not grow the table without bound.
void RateLimiter::prune(Clock::time_point now) {
    for (auto it = mBuckets.begin(); it != mBuckets.end();) {
        const double elapsed = std::chrono::duration<double>(now - it->second.last).count();
        if (it->second.tokens + elapsed * mRate >= mBurst)
            it = mBuckets.erase(it);
        else
            ++it;
    }
    if (mBuckets.size() >= kMaxClients) mBuckets.clear();
}

} // namespace svr::net
