// The CPU backend: builds the cut, fetches its bricks from the provider (synchronously, in
// parallel), and runs the per-pixel RayCaster over a thread pool that every session shares
// fairly. Each session's context keeps the previous frame's bricks referenced, so a frame that
// needs the same bricks (a transfer-function change, a small camera move) does not ask the
// provider again. A brick that fails to load is remembered and drawn as missing: its nearest
// ancestor stands in and the frame is not final. Empty space (RenderOptions::skipEmpty) is
// skipped three ways: the cut leaves out transparent bricks, the core jumps over transparent
// macro cells inside bricks (macro_cells.h; contexts keep each brick's cell ranges with the
// brick), and pixels whose rays cannot meet the cut get the background without a ray.
#pragma once

#include <cstdint>
#include <mutex>
#include <string>
#include <unordered_map>

#include "core/thread_pool.h"
#include "render/cut.h"
#include "render/renderer.h"

namespace svr {

class CpuRenderer : public Renderer {
public:
    explicit CpuRenderer(unsigned threads = 0);
    const char* name() const override { return "cpu"; }
    std::unique_ptr<FrameContext> makeContext() override;
    using Renderer::render;
    RenderStats render(FrameContext& context, BrickProvider& provider, const View& view,
                       const RenderOptions& options, const FrameOutput& output) override;
    void forget(const BrickProvider& provider) override;

private:
    using BrickMap = std::unordered_map<std::uint64_t, BrickPtr>;
    struct Fetched;
    Fetched fetch(BrickProvider& provider, const Cut& cut, const BrickMap& previous,
                  const BrickMap& fetchedBefore);
    bool broken(std::uint64_t datasetId, std::uint64_t key, std::string* why = nullptr) const;
    bool anyBroken(std::uint64_t datasetId) const;

    ThreadPool mPool;
    mutable std::mutex mBrokenMutex;
    // Per dataset id: bricks that failed to load, with the error, never asked for again.
    std::unordered_map<std::uint64_t, std::unordered_map<std::uint64_t, std::string>> mBroken;
};

} // namespace svr
