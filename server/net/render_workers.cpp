#include "net/render_workers.h"

#include <tuple>

#include "core/error.h"

namespace svr::net {

RenderWorkers::RenderWorkers(std::vector<WorkerRenderer> renderers, unsigned framesAtOnce,
                             std::size_t maxQueued) {
    if (renderers.empty()) throw Error("a server needs at least one render worker");
    for (WorkerRenderer& r : renderers)
        mWorkers.push_back(std::make_unique<RenderWorker>(std::move(r.name), std::move(r.renderer),
                                                          framesAtOnce, maxQueued));
}

RenderWorker& RenderWorkers::placeSession() {
    std::lock_guard<std::mutex> lock(mPlaceMutex);
    RenderWorker* best = nullptr;
    std::tuple<int, std::size_t> bestKey{};
    for (auto& w : mWorkers) {
        const std::tuple<int, std::size_t> key{w->sessions.load(), w->service.load()};
        if (!best || key < bestKey) {
            best = w.get();
            bestKey = key;
        }
    }
    ++best->sessions;
    return *best;
}

void RenderWorkers::releaseSession(RenderWorker& worker) {
    --worker.sessions;
}

RenderWorker& RenderWorkers::forRequest() {
    RenderWorker* best = nullptr;
    std::tuple<std::size_t, int> bestKey{};
    for (auto& w : mWorkers) {
        const std::tuple<std::size_t, int> key{w->service.load(), w->sessions.load()};
        if (!best || key < bestKey) {
            best = w.get();
            bestKey = key;
        }
    }
    return *best;
}

void RenderWorkers::forget(const BrickProvider& provider) {
    for (auto& w : mWorkers)
        w->service.renderer().forget(provider);
}

void RenderWorkers::shutdown() {
    for (auto& w : mWorkers)
        w->service.shutdown();
}

std::size_t RenderWorkers::queued() const {
    std::size_t n = 0;
    for (const auto& w : mWorkers)
        n += w->service.queued();
    return n;
}

} // namespace svr::net
