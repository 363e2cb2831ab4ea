// The server's counters and histograms, written out in Prometheus text format at /metrics:
// frames by kind, render / encode / queue / send time histograms, stream sessions, errors by
// kind, and (read when scraped) bricks resident and loaded and the host cache's hit rate.
// Thread-safe; recording is a few atomic adds.
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>

namespace svr::net {

struct ServerContext;

enum class FrameKind { Interactive, Refine, Final, Http };
constexpr int kFrameKinds = 4;
const char* toString(FrameKind kind);

class Metrics {
public:
    // One frame rendered and encoded; bytes: the image's size. `bricksLoaded`, `bytesResident`
    // from its RenderStats.
    void frame(FrameKind kind, double renderMs, double encodeMs, double queueMs, std::size_t bytes,
               std::int64_t bricksLoaded, std::uint64_t bytesResident);
    void sent(double sendMs);          // a frame's write completed
    void dropped();                    // an interactive frame replaced before it was sent
    void cancelled();                  // a stale frame cancelled (latest input wins)
    void error(const std::string& kind); // e.g. "bad_message", "render", "auth", "origin"
    void httpRequest(int status);        // one HTTP answer written (or failed to be), by status

    // The whole exposition; `context` gives the gauges read at scrape time.
    std::string prometheusText(const ServerContext& context) const;

private:
    // Cumulative histogram buckets in milliseconds (Prometheus "le").
    static constexpr std::array<double, 12> kBucketsMs{0.5, 1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024};
    struct Histogram {
        std::array<std::atomic<std::uint64_t>, kBucketsMs.size() + 1> buckets{}; // last: +Inf
        std::atomic<std::uint64_t> count{0};
        std::atomic<std::uint64_t> sumMicros{0};
        void observe(double ms);
        void write(std::string& out, const char* name, const char* help) const;
    };
    std::array<std::atomic<std::uint64_t>, kFrameKinds> mFrames{};
    std::atomic<std::uint64_t> mBytesOut{0}, mBricksLoaded{0}, mBytesResident{0}, mDropped{0},
        mCancelled{0};
    Histogram mRender, mEncode, mQueue, mSend;
    mutable std::mutex mErrorMutex;
    std::map<std::string, std::uint64_t> mErrors;
    std::map<int, std::uint64_t> mHttpRequests; // under mErrorMutex
};

} // namespace svr::net
