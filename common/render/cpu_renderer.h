// The CPU backend: builds the cut, fetches its bricks from the provider (synchronously, in
// parallel, so every frame is final), and runs the per-pixel RayCaster over a thread pool.
// Bricks of the previous frame stay referenced, so a frame that needs the same bricks (a
// transfer-function change, a small camera move) does not ask the provider again.
#pragma once

#include <cstdint>
#include <mutex>
#include <unordered_map>

#include "core/thread_pool.h"
#include "render/cut.h"
#include "render/renderer.h"

namespace svr {

class CpuRenderer : public Renderer {
public:
    explicit CpuRenderer(unsigned threads = 0);
    const char* name() const override { return "cpu"; }
    RenderResult render(BrickProvider& provider, const View& view,
                        const RenderOptions& options = {}) override;
    void forget(const BrickProvider& provider) override;

private:
    ThreadPool mPool;
    std::mutex mMutex;
    const BrickProvider* mLastProvider = nullptr;
    ValueRange mRange; // the last provider's stored value range
    std::unordered_map<std::uint64_t, BrickPtr> mBricks; // the last frame's payload bricks
};

} // namespace svr
