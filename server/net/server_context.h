// What every connection of one svr-server shares: its options, the datasets, the render
// workers, the metrics, and the count of stream sessions. Made once in main and outlives every
// session (sessions hold it by reference).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "net/metrics.h"
#include "net/rate_limiter.h"
#include "net/render_workers.h"
#include "store/dataset_registry.h"

namespace svr::net {

struct ServerOptions {
    std::string dataDir;                      // --data: every dataset folder under it
    std::string listenAddress = "127.0.0.1";  // --listen ADDR:PORT
    unsigned short port = 8080;               // 0: any free port (printed at start)
    std::string backend = "auto";             // --backend auto|cpu|cuda
    std::string token;                        // --token or SVR_TOKEN; empty: none required
    std::vector<std::string> allowedOrigins;  // --allow-origin ...; empty: same host only
    int maxSessions = 64;                     // --max-sessions: stream sessions at once
    int maxConnections = 1024;                // --max-connections: HTTP connections (503 beyond)
    double rateLimit = 100;                   // --rate-limit: /api/v1 requests per s per address (0: off)
    std::vector<std::string> trustedProxies;  // --trusted-proxy: X-Forwarded-For names the client
    std::string webDir;                       // --web: static files served at /
    unsigned ioThreads = 2;                   // --io-threads
    std::string gpus;                         // --gpus all|N|D,D,...: one worker per entry (empty: GPU 0)
    unsigned cpuWorkers = 1;                  // --workers: CPU render workers
    unsigned framesAtOnce = 0;                // --concurrent-frames per worker (0: backend's default)
    std::string name;                         // --name (empty: HOST:PORT once listening)
    std::uint64_t hostCacheBytes = 2ull << 30; // --host-cache MB
    std::uint64_t gpuMemoryBytes = 4ull << 30; // --gpu-memory MB (the CUDA brick budget)
    // Limits (SPEC §11); each answered with its status or close code.
    std::size_t maxHttpBody = 1 << 20;        // 413
    std::size_t maxWsMessage = 1 << 20;       // close 1009
    int maxImageSide = 4096;                  // 400
    std::chrono::milliseconds writeTimeout{10000}; // a client that stops reading is dropped
    std::chrono::seconds pingInterval{20};    // under a proxy's 60 s read timeout
};

struct ServerContext {
    ServerContext(ServerOptions o, std::vector<WorkerRenderer> renderers)
        : options(std::move(o)),
          workers(std::move(renderers), options.framesAtOnce,
                  std::size_t(4 * std::max(8, options.maxSessions))),
          registry(options.dataDir, RegistryOptions{options.hostCacheBytes, {}}),
          rateLimiter(options.rateLimit, 2 * options.rateLimit), name(options.name) {
        registry.onRelease([this](const BrickProvider& p) { workers.forget(p); });
    }

    const ServerOptions options;
    RenderWorkers workers;    // before the registry: released datasets are forgotten by each renderer
    DatasetRegistry registry;
    Metrics metrics;
    RateLimiter rateLimiter; // --rate-limit per client address, bursts of twice that
    std::atomic<int> streamSessions{0}; // open streams, places reserved before the upgrade
    // How this server calls itself in ready messages, /healthz and /metrics (--name, or the
    // address it listens on); set in main before the I/O threads start, read-only after.
    std::string name;

    // Takes one of the --max-sessions places, or returns false when all are taken. A
    // compare-and-swap, so upgrades on several I/O threads at once never exceed the cap.
    bool reserveStreamSession() {
        int open = streamSessions.load();
        while (open < options.maxSessions)
            if (streamSessions.compare_exchange_weak(open, open + 1)) return true;
        return false;
    }
};

} // namespace svr::net
