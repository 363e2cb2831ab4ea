#include "render/cpu_renderer.h"

#include <atomic>
#include <chrono>

#include "core/error.h"
#include "render/cut.h"
#include "render/frame_plan.h"
#include "render/ray_caster.h"

namespace svr {

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

constexpr int kTile = 8;

} // namespace

CpuRenderer::CpuRenderer(unsigned threads) : mPool(threads) {}

void CpuRenderer::forget(const BrickProvider& provider) {
    std::lock_guard<std::mutex> lock(mMutex);
    if (&provider != mLastProvider) return;
    mBricks.clear();
    mLastProvider = nullptr;
}

RenderResult CpuRenderer::render(BrickProvider& provider, const View& view,
                                 const RenderOptions& options) {
    std::lock_guard<std::mutex> lock(mMutex);
    auto start = std::chrono::steady_clock::now();
    const LevelGeometry& geometry = provider.geometry();
    if (&provider != mLastProvider) {
        mBricks.clear();
        mLastProvider = &provider;
        mRange = storedValueRange(provider, view.method);
    }
    FramePlan plan = planFrame(provider, view, options, mRange);

    RenderResult result;
    RenderStats& stats = result.stats;
    stats.tolerance = view.tolerance;
    result.image.width = view.width;
    result.image.height = view.height;
    std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
    result.image.rgba.assign(pixels * 4, 0);
    if (options.floatImage) result.image.rgbaF.assign(pixels * 4, 0.f);

    Cut cut = plan.hasData ? buildCut(provider, plan.tf, plan.camera, plan.cutParams) : Cut{};
    stats.cutMs = msSince(start);

    // Fetch the cut's payload bricks, reusing the previous frame's.
    auto fetchStart = std::chrono::steady_clock::now();
    std::vector<BrickPtr> bricks(cut.slots.size());
    std::atomic<std::int64_t> loaded{0};
    mPool.parallelFor(std::int64_t(bricks.size()), [&](std::int64_t i) {
        const BrickKey& key = cut.slots[std::size_t(i)];
        auto found = mBricks.find(key.pack());
        if (found != mBricks.end()) {
            bricks[std::size_t(i)] = found->second;
        } else {
            bricks[std::size_t(i)] = provider.brick(key);
            ++loaded;
        }
    }, 1);
    std::unordered_map<std::uint64_t, BrickPtr> held;
    std::vector<const SplitVoxel*> splitTable(bricks.size(), nullptr);
    std::vector<const std::uint16_t*> valueTable(bricks.size(), nullptr);
    std::vector<std::int32_t> uniformSlot(bricks.size(), -1);
    int apron = -1;
    for (std::size_t i = 0; i < bricks.size(); ++i) {
        const BrickPtr& b = bricks[i];
        if (!b) throw Error("brick provider returned no brick for a brick the node index lists");
        if (b->edge != geometry.brickEdge)
            throw Error("brick edge " + std::to_string(b->edge) + " differs from the dataset's " +
                        std::to_string(geometry.brickEdge));
        held.emplace(cut.slots[i].pack(), b);
        stats.cutBytes += b->payloadBytes();
        if (b->uniform) { // the node index said otherwise; draw it as the constant it is
            uniformSlot[i] = b->uniformValue;
            continue;
        }
        if (apron < 0) apron = b->apron;
        if (b->apron != apron) throw Error("bricks of one method have different aprons");
        bool split = view.method == Method::Split;
        std::size_t have = split ? b->split.size() : b->values.size();
        if (have != b->voxelCount())
            throw Error("brick payload has " + std::to_string(have) + " voxels, expected " +
                        std::to_string(b->voxelCount()));
        if (split)
            splitTable[i] = b->split.data();
        else
            valueTable[i] = b->values.data();
    }
    for (CutNode& n : cut.nodes)
        if (n.leaf && n.slot >= 0 && uniformSlot[std::size_t(n.slot)] >= 0) {
            n.uniformValue = std::uint16_t(uniformSlot[std::size_t(n.slot)]);
            n.slot = -1;
        }
    mBricks.swap(held);
    stats.fetchMs = msSince(fetchStart);

    auto traceStart = std::chrono::steady_clock::now();
    RenderFrame frame = frameTemplate(plan, view, geometry.brickEdge, apron < 0 ? 0 : apron);
    frame.nodes = cut.nodes.data();
    frame.nodeCount = int(cut.nodes.size());
    frame.splitBricks = splitTable.data();
    frame.valueBricks = valueTable.data();
    frame.rgba8 = result.image.rgba.data();
    frame.rgbaF = options.floatImage ? result.image.rgbaF.data() : nullptr;
    RayCaster caster{frame};
    int tilesX = (view.width + kTile - 1) / kTile, tilesY = (view.height + kTile - 1) / kTile;
    mPool.parallelFor(std::int64_t(tilesX) * tilesY, [&](std::int64_t tile) {
        int tx = int(tile % tilesX) * kTile, ty = int(tile / tilesX) * kTile;
        for (int y = ty; y < ty + kTile && y < view.height; ++y)
            for (int x = tx; x < tx + kTile && x < view.width; ++x) caster(y * view.width + x);
    }, 4);
    stats.traceMs = msSince(traceStart);

    addCutStats(cut, stats);
    stats.bricksLoaded = loaded;
    for (const auto& kv : mBricks) stats.bytesResident += kv.second->payloadBytes();
    stats.timeMs = msSince(start);
    return result;
}

} // namespace svr
