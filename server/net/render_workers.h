// The render workers of one server: one per GPU (--gpus), or --workers of them on the CPU, each
// with its own Renderer (its brick pool and streams on the GPU, its thread pool on the CPU) and
// its own RenderService. The host cache of decoded bricks is the dataset registry's, so every
// worker shares it. A stream session is placed on the worker with the fewest sessions when its
// hello arrives and stays there (its frame context belongs to that renderer); an HTTP render
// goes to the worker with the shortest queue.
#pragma once

#include <atomic>
#include <cstddef>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "net/render_service.h"

namespace svr::net {

struct RenderWorker {
    RenderWorker(std::string workerName, std::unique_ptr<Renderer> renderer, unsigned framesAtOnce,
                 std::size_t maxQueued)
        : name(std::move(workerName)), service(std::move(renderer), framesAtOnce, maxQueued) {}
    const std::string name; // "cuda:0", "cpu:1": the backend and the worker's index or device
    RenderService service;
    std::atomic<int> sessions{0}; // stream sessions placed here now
};

// A renderer for one worker and the name it is reported under.
struct WorkerRenderer {
    std::string name;
    std::unique_ptr<Renderer> renderer;
};

class RenderWorkers {
public:
    // At least one renderer; every worker renders framesAtOnce frames at once (0: the backend's
    // default) and queues up to maxQueued jobs.
    RenderWorkers(std::vector<WorkerRenderer> renderers, unsigned framesAtOnce,
                  std::size_t maxQueued);

    std::size_t size() const { return mWorkers.size(); }
    RenderWorker& operator[](std::size_t i) { return *mWorkers[i]; }
    const RenderWorker& operator[](std::size_t i) const { return *mWorkers[i]; }
    const char* backend() const { return mWorkers.front()->service.renderer().name(); }

    // The worker for a new stream session: the fewest sessions, then the least load, then the
    // lowest index. Counted there until releaseSession.
    RenderWorker& placeSession();
    void releaseSession(RenderWorker& worker);
    // The worker for one HTTP render: the least load (jobs queued or rendering), then the fewest
    // sessions, then the lowest index.
    RenderWorker& forRequest();

    // Every worker's renderer drops what it keeps of `provider` (before the provider goes).
    void forget(const BrickProvider& provider);
    // Every worker's RenderService::shutdown.
    void shutdown();
    std::size_t queued() const; // jobs waiting, all workers together

private:
    std::vector<std::unique_ptr<RenderWorker>> mWorkers;
    std::mutex mPlaceMutex; // placements one at a time, so two at once never pick the same idle worker
};

} // namespace svr::net
