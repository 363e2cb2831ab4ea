#include "net/metrics.h"

#include <algorithm>
#include <cstdarg>
#include <cstdio>

#include "net/server_context.h"

namespace svr::net {

const char* toString(FrameKind kind) {
    switch (kind) {
    case FrameKind::Interactive:
        return "interactive";
    case FrameKind::Refine:
        return "refine";
    case FrameKind::Final:
        return "final";
    case FrameKind::Http:
        return "http";
    }
    return "unknown";
}

void Metrics::Histogram::observe(double ms) {
    for (std::size_t i = 0; i < kBucketsMs.size(); ++i)
        if (ms <= kBucketsMs[i]) {
            ++buckets[i];
            break;
        }
    if (ms > kBucketsMs.back()) ++buckets.back();
    ++count;
    sumMicros += std::uint64_t(std::max(0.0, ms) * 1000.0);
}

namespace {
void line(std::string& out, const char* fmt, ...) __attribute__((format(printf, 2, 3)));
void line(std::string& out, const char* fmt, ...) {
    char buffer[512];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buffer, sizeof buffer, fmt, args);
    va_end(args);
    out += buffer;
    out += '\n';
}
// One scalar series with its HELP and TYPE lines.
void scalar(std::string& out, const char* name, const char* type, const char* help, double value) {
    line(out, "# HELP %s %s", name, help);
    line(out, "# TYPE %s %s", name, type);
    line(out, "%s %.17g", name, value);
}

} // namespace

void Metrics::Histogram::write(std::string& out, const char* name, const char* help) const {
    line(out, "# HELP %s %s", name, help);
    line(out, "# TYPE %s histogram", name);
    std::uint64_t cumulative = 0;
    for (std::size_t i = 0; i < kBucketsMs.size(); ++i) {
        cumulative += buckets[i];
        line(out, "%s_bucket{le=\"%g\"} %llu", name, kBucketsMs[i] / 1000.0,
             (unsigned long long)cumulative);
    }
    cumulative += buckets.back();
    line(out, "%s_bucket{le=\"+Inf\"} %llu", name, (unsigned long long)cumulative);
    line(out, "%s_sum %.6f", name, double(sumMicros.load()) / 1e6);
    line(out, "%s_count %llu", name, (unsigned long long)count.load());
}

void Metrics::frame(FrameKind kind, double renderMs, double encodeMs, double queueMs,
                    std::size_t bytes, std::int64_t bricksLoaded, std::uint64_t bytesResident) {
    ++mFrames[std::size_t(kind)];
    mRender.observe(renderMs);
    mEncode.observe(encodeMs);
    mQueue.observe(queueMs);
    mBytesOut += bytes;
    mBricksLoaded += std::uint64_t(std::max<std::int64_t>(0, bricksLoaded));
    mBytesResident = bytesResident;
}

void Metrics::sent(double sendMs) {
    mSend.observe(sendMs);
}
void Metrics::dropped() {
    ++mDropped;
}
void Metrics::cancelled() {
    ++mCancelled;
}

void Metrics::error(const std::string& kind) {
    std::lock_guard<std::mutex> lock(mErrorMutex);
    ++mErrors[kind];
}

void Metrics::httpRequest(int status) {
    std::lock_guard<std::mutex> lock(mErrorMutex);
    ++mHttpRequests[status];
}

std::string Metrics::prometheusText(const ServerContext& context) const {
    std::string out;
    line(out, "# HELP svr_frames_total Frames rendered and encoded, by kind.");
    line(out, "# TYPE svr_frames_total counter");
    for (int k = 0; k < kFrameKinds; ++k)
        line(out, "svr_frames_total{kind=\"%s\"} %llu", toString(FrameKind(k)),
             (unsigned long long)mFrames[std::size_t(k)].load());
    scalar(out, "svr_frames_dropped_total", "counter",
           "Interactive frames replaced by a newer one before they were sent.",
           double(mDropped.load()));
    scalar(out, "svr_frames_cancelled_total", "counter",
           "Stale frames cancelled because newer input arrived.", double(mCancelled.load()));
    scalar(out, "svr_image_bytes_total", "counter", "Bytes of encoded images produced.",
           double(mBytesOut.load()));
    mRender.write(out, "svr_render_seconds", "Time to render a frame.");
    mEncode.write(out, "svr_encode_seconds", "Time to encode a frame (JPEG or PNG).");
    mQueue.write(out, "svr_queue_seconds", "Time a frame job waited for a render worker.");
    mSend.write(out, "svr_send_seconds", "Time to write a frame to its client.");
    scalar(out, "svr_bricks_loaded_total", "counter",
           "Bricks loaded by frames (store reads or GPU uploads).", double(mBricksLoaded.load()));
    scalar(out, "svr_bricks_resident_bytes", "gauge",
           "Brick bytes the renderer held after the last frame.", double(mBytesResident.load()));
    const auto& cache = context.registry.cache();
    scalar(out, "svr_host_cache_bytes", "gauge",
           "Decoded bricks in the host cache shared by all datasets.",
           double((cache ? cache->bytes() : 0)));
    std::uint64_t hits = 0, misses = 0;
    for (const auto& store : context.registry.openStores()) {
        StoreStats s = store->stats();
        hits += s.cacheHits;
        misses += s.cacheMisses;
    }
    scalar(out, "svr_host_cache_hits_total", "counter",
           "Brick requests the host cache answered (open datasets).", double(hits));
    scalar(out, "svr_host_cache_misses_total", "counter",
           "Brick requests that read the database (open datasets).", double(misses));
    scalar(out, "svr_host_cache_hit_ratio", "gauge", "Hits over requests of the open datasets.",
           double(hits + misses ? double(hits) / double(hits + misses) : 0.0));
    scalar(out, "svr_stream_sessions", "gauge", "Stream (WebSocket) sessions open now.",
           double(context.streamSessions.load()));
    scalar(out, "svr_render_queue", "gauge", "Frame jobs waiting for a render worker.",
           double(context.workers.queued()));
    // Per render worker (one per GPU, or per --workers on the CPU).
    struct PerWorker {
        const char* name;
        const char* type;
        const char* help;
        double (*value)(const RenderWorker&);
    };
    const PerWorker perWorker[] = {
        {"svr_worker_sessions", "gauge", "Stream sessions placed on the worker now.",
         [](const RenderWorker& w) { return double(w.sessions.load()); }},
        {"svr_worker_queue", "gauge", "Frame jobs queued or rendering on the worker now.",
         [](const RenderWorker& w) { return double(w.service.load()); }},
        {"svr_worker_frames_total", "counter", "Frames the worker rendered (not cancelled).",
         [](const RenderWorker& w) { return double(w.service.framesRendered()); }},
        {"svr_worker_bricks_resident_bytes", "gauge",
         "Brick bytes the worker's renderer held after its latest frame.",
         [](const RenderWorker& w) { return double(w.service.bytesResident()); }},
    };
    for (const PerWorker& m : perWorker) {
        line(out, "# HELP %s %s", m.name, m.help);
        line(out, "# TYPE %s %s", m.name, m.type);
        for (std::size_t i = 0; i < context.workers.size(); ++i)
            line(out, "%s{worker=\"%s\"} %.17g", m.name, context.workers[i].name.c_str(),
                 m.value(context.workers[i]));
    }
    line(out, "# HELP svr_errors_total Errors answered, by kind.");
    line(out, "# TYPE svr_errors_total counter");
    std::lock_guard<std::mutex> lock(mErrorMutex);
    for (const auto& [kind, n] : mErrors)
        line(out, "svr_errors_total{kind=\"%s\"} %llu", kind.c_str(), (unsigned long long)n);
    line(out, "# HELP svr_http_requests_total HTTP requests answered, by status code.");
    line(out, "# TYPE svr_http_requests_total counter");
    for (const auto& [code, n] : mHttpRequests)
        line(out, "svr_http_requests_total{code=\"%d\"} %llu", code, (unsigned long long)n);
    return out;
}

} // namespace svr::net
