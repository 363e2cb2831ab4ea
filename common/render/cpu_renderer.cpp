#include "render/cpu_renderer.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "render/cut.h"
#include "render/depth_bounds.h"
#include "render/frame_plan.h"
#include "render/macro_cells.h"
#include "render/ray_caster.h"
#include "render/specular_table.h"
#include "render/yuv.h"

namespace svr {

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

constexpr int kTile = 16; // even, so a tile holds whole 2x2 chroma blocks

struct CpuFrameContext : FrameContext {
    std::uint64_t datasetId = 0;
    std::unordered_map<std::uint64_t, BrickPtr> bricks; // the last frame's payload bricks
    // The macro cells of the last frame's bricks, by key: their value ranges and which of them
    // occupancyTf leaves visible (empty until asked for under it).
    struct MacroCells {
        std::vector<std::uint32_t> ranges;
        std::vector<std::uint8_t> occupied;
    };
    std::unordered_map<std::uint64_t, MacroCells> macroCells;
    TransferFunction occupancyTf;                       // the last frame's
    std::vector<std::uint8_t> occupancy;                // this frame's, per slot and cell
    std::vector<std::uint8_t> scratch;                  // RGBA behind a Yuv420 output
    std::vector<float> specular;                        // this frame's SpecularTable
};


// One tile's pixels; those no ray of which can draw anything (by the depth tiles, when there are
// some) get the background, the others are drawn within their tile's bounds, from its list of
// leaves where it has one.
void traceTile(const RayCaster& caster, const DepthBounds* bounds, int x0, int y0, int x1, int y1) {
    const int width = caster.f.camera.width;
    std::uint8_t background[4]; // what write(pixel, Rgba{}) stores, the same for every pixel
    caster.toRgba8(Rgba{}, background);
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) {
            if (!bounds) {
                caster(y * width + x);
            } else if (!bounds->any(x, y)) {
                const std::int64_t pixel = std::int64_t(y) * width + x;
                if (caster.f.rgba8) std::memcpy(caster.f.rgba8 + 4 * pixel, background, 4);
                if (caster.f.rgbaF) std::fill_n(caster.f.rgbaF + 4 * pixel, 4, 0.f);
            } else {
                int count = 0;
                const std::int32_t* leaves = bounds->leavesOf(x, y, count);
                if (leaves)
                    caster(y * width + x, bounds->near(x, y), bounds->far(x, y), leaves, count);
                else
                    caster(y * width + x, bounds->near(x, y), bounds->far(x, y));
            }
        }
}

bool isCancelled(const RenderOptions& options) {
    return options.cancel && options.cancel->cancelled();
}

// The cut's cell ranges (kept from earlier frames, computed for new bricks) and their
// occupancy under this frame's transfer function (kept too while the visible values stay).
void markOccupiedCells(ThreadPool& pool, CpuFrameContext& context, const Cut& cut,
                       const std::vector<BrickPtr>& bricks, const TransferFunction& tf,
                       Method method, int brickEdge) {
    const int margin = method == Method::Linear ? 1 : 0; // a sample reads its trilinear cell
    if (!tf.sameOpacity(context.occupancyTf)) {
        for (auto& entry : context.macroCells) entry.second.occupied.clear();
        context.occupancyTf = tf;
    }
    std::unordered_map<std::uint64_t, CpuFrameContext::MacroCells> kept;
    std::vector<CpuFrameContext::MacroCells*> perSlot(cut.slots.size(), nullptr);
    for (std::size_t i = 0; i < cut.slots.size(); ++i) {
        const std::uint64_t key = cut.slots[i].pack();
        auto& cells = kept[key];
        auto found = context.macroCells.find(key);
        if (found != context.macroCells.end()) std::swap(cells, found->second);
        perSlot[i] = &cells;
    }
    const std::size_t cells = std::size_t(macroCellsPerEdge(brickEdge));
    const std::size_t perBrick = cells * cells * cells;
    context.occupancy.assign(cut.slots.size() * perBrick, 0);
    pool.parallelFor(
        std::int64_t(cut.slots.size()),
        [&](std::int64_t i) {
            auto& r = perSlot[std::size_t(i)]->ranges;
            auto& m = perSlot[std::size_t(i)]->occupied;
            if (r.empty()) r = macroCellRanges(*bricks[std::size_t(i)], margin);
            if (r.size() != perBrick) return; // a uniform brick (the cut draws it as a constant)
            if (m.size() != perBrick) {
                m.resize(perBrick);
                markOccupied(r, tf, m.data());
            }
            std::copy(m.begin(), m.end(), context.occupancy.begin() + std::ptrdiff_t(std::size_t(i) * perBrick));
        },
        4);
    context.macroCells.swap(kept);
}

} // namespace

struct CpuRenderer::Fetched {
    std::vector<BrickPtr> bricks;    // per cut slot; null where it failed
    std::vector<std::string> errors; // per cut slot
    std::int64_t loaded = 0;
    bool anyFailed = false;
};

CpuRenderer::CpuRenderer(unsigned threads) : mPool(threads) {}

std::unique_ptr<FrameContext> CpuRenderer::makeContext() {
    return std::make_unique<CpuFrameContext>();
}

void CpuRenderer::forget(const BrickProvider& provider) {
    // Contexts hold decoded bricks only (never the provider); they let go at their next frame.
    std::lock_guard<std::mutex> lock(mBrokenMutex);
    mBroken.erase(provider.datasetId());
}

bool CpuRenderer::broken(std::uint64_t datasetId, std::uint64_t key, std::string* why) const {
    std::lock_guard<std::mutex> lock(mBrokenMutex);
    auto dataset = mBroken.find(datasetId);
    if (dataset == mBroken.end()) return false;
    auto found = dataset->second.find(key);
    if (found == dataset->second.end()) return false;
    if (why) *why = found->second;
    return true;
}

bool CpuRenderer::anyBroken(std::uint64_t datasetId) const {
    std::lock_guard<std::mutex> lock(mBrokenMutex);
    auto dataset = mBroken.find(datasetId);
    return dataset != mBroken.end() && !dataset->second.empty();
}

CpuRenderer::Fetched CpuRenderer::fetch(BrickProvider& provider, const Cut& cut,
                                        const BrickMap& previous, const BrickMap& fetchedBefore) {
    Fetched f;
    f.bricks.resize(cut.slots.size());
    f.errors.resize(cut.slots.size());
    std::atomic<std::int64_t> loaded{0};
    mPool.parallelFor(
        std::int64_t(cut.slots.size()),
        [&](std::int64_t i) {
            const BrickKey& key = cut.slots[std::size_t(i)];
            for (const BrickMap* map : {&previous, &fetchedBefore}) {
                auto found = map->find(key.pack());
                if (found != map->end()) {
                    f.bricks[std::size_t(i)] = found->second;
                    return;
                }
            }
            try {
                BrickPtr b = provider.brick(key);
                if (!b)
                    throw Error("the provider returned no brick for a brick its node index lists");
                f.bricks[std::size_t(i)] = std::move(b);
                ++loaded;
            } catch (const std::exception& e) {
                f.errors[std::size_t(i)] = e.what();
            }
        },
        1);
    f.loaded = loaded;
    const std::uint64_t id = provider.datasetId();
    for (std::size_t i = 0; i < cut.slots.size(); ++i) {
        if (f.bricks[i]) continue;
        f.anyFailed = true;
        std::lock_guard<std::mutex> lock(mBrokenMutex);
        mBroken[id].emplace(cut.slots[i].pack(), f.errors[i]);
    }
    return f;
}

RenderStats CpuRenderer::render(FrameContext& frameContext, BrickProvider& provider,
                                const View& view, const RenderOptions& options,
                                const FrameOutput& output) {
    auto start = std::chrono::steady_clock::now();
    validate(output, false);
    auto& context = dynamic_cast<CpuFrameContext&>(frameContext);
    const LevelGeometry& geometry = provider.geometry();
    const std::uint64_t id = provider.datasetId();
    if (context.datasetId != id) {
        context.bricks.clear();
        context.macroCells.clear();
        context.datasetId = id;
    }
    FramePlan plan = planFrame(provider, view, options, cachedStoredRange(provider, view.method));
    RenderStats stats;
    stats.tolerance = view.tolerance;
    auto cancelled = [&] {
        stats.cancelled = true;
        stats.final = false;
        stats.timeMs = msSince(start);
        return stats;
    };

    // The cut, with bricks known to be broken drawn from their ancestors; a brick that fails
    // now is remembered and the cut is made again, until every brick it names has loaded.
    CutParams params = plan.cutParams;
    std::unordered_map<std::uint64_t, std::string> brokenSeen; // broken bricks the cut asked for
    auto availableUnlessBroken = [this, id, &brokenSeen](const BrickKey& key) {
        std::string why;
        if (!broken(id, key.pack(), &why)) return true;
        brokenSeen.emplace(key.pack(), why);
        return false;
    };
    if (anyBroken(id)) params.available = availableUnlessBroken;
    Cut cut;
    Fetched fetched;
    BrickMap held; // bricks fetched by this frame's passes
    double fetchMs = 0;
    for (int pass = 0;; ++pass) {
        cut = plan.hasData ? buildCut(provider, plan.tf, plan.camera, params) : Cut{};
        if (pass == 0) stats.cutMs = msSince(start);
        if (isCancelled(options)) return cancelled();
        auto fetchStart = std::chrono::steady_clock::now();
        fetched = fetch(provider, cut, context.bricks, held);
        stats.bricksLoaded += fetched.loaded;
        fetchMs += msSince(fetchStart);
        for (std::size_t i = 0; i < cut.slots.size(); ++i)
            if (fetched.bricks[i]) held.emplace(cut.slots[i].pack(), fetched.bricks[i]);
        if (!fetched.anyFailed) break;
        if (pass > geometry.levelCount) throw Error("internal: broken bricks keep failing the cut");
        params.available = availableUnlessBroken;
    }
    stats.fetchMs = fetchMs;
    stats.bricksBroken = std::int64_t(brokenSeen.size());
    if (!brokenSeen.empty()) { // the lowest key's error: the same every frame
        auto first = brokenSeen.begin();
        for (auto it = brokenSeen.begin(); it != brokenSeen.end(); ++it)
            if (it->first < first->first) first = it;
        stats.problem = first->second;
    }

    std::vector<const SplitVoxel*> splitTable(cut.slots.size(), nullptr);
    std::vector<const std::uint16_t*> valueTable(cut.slots.size(), nullptr);
    std::vector<std::int32_t> uniformSlot(cut.slots.size(), -1);
    std::unordered_map<std::uint64_t, BrickPtr> kept;
    int apron = -1;
    for (std::size_t i = 0; i < cut.slots.size(); ++i) {
        const BrickPtr& b = fetched.bricks[i];
        if (b->edge != geometry.brickEdge)
            throw Error("brick edge " + std::to_string(b->edge) + " differs from the dataset's " +
                        std::to_string(geometry.brickEdge));
        kept.emplace(cut.slots[i].pack(), b);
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
    context.bricks.swap(kept);
    if (options.skipEmpty)
        markOccupiedCells(mPool, context, cut, fetched.bricks, plan.tf, view.method,
                          geometry.brickEdge);

    auto traceStart = std::chrono::steady_clock::now();
    const bool yuv = output.format == PixelFormat::Yuv420;
    const std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
    if (yuv && context.scratch.size() < pixels * 4) context.scratch.resize(pixels * 4);
    RenderFrame frame = frameTemplate(plan, view, geometry.brickEdge, apron < 0 ? 0 : apron);
    fillSpecularTable(frame.lighting, context.specular);
    if (!context.specular.empty())
        frame.specular = SpecularTable{context.specular.data(), int(context.specular.size())};
    frame.nodes = cut.nodes.data();
    frame.nodeCount = int(cut.nodes.size());
    frame.splitBricks = splitTable.data();
    frame.valueBricks = valueTable.data();
    frame.occupancy = options.skipEmpty ? context.occupancy.data() : nullptr;
    frame.rgba8 = yuv ? context.scratch.data() : output.rgba;
    frame.rgbaF = output.rgbaF;
    const YuvPlanes planes{output.planes[0], output.planes[1], output.planes[2], view.width,
                           view.height};
    RayCaster caster{frame};
    DepthBounds bounds;
    if (options.skipEmpty) bounds = depthBounds(cut, frame, plan.spacing, mPool);
    const int tilesX = (view.width + kTile - 1) / kTile, tilesY = (view.height + kTile - 1) / kTile;
    std::atomic<bool> stopped{false};
    mPool.parallelFor(
        std::int64_t(tilesX) * tilesY,
        [&](std::int64_t tile) {
            if (stopped.load(std::memory_order_relaxed)) return;
            if (isCancelled(options)) {
                stopped = true;
                return;
            }
            const int tx = int(tile % tilesX) * kTile, ty = int(tile / tilesX) * kTile;
            const int xEnd = std::min(tx + kTile, view.width),
                      yEnd = std::min(ty + kTile, view.height);
            traceTile(caster, options.skipEmpty ? &bounds : nullptr, tx, ty, xEnd, yEnd);
            if (yuv)
                for (int by = ty / 2; by < (yEnd + 1) / 2; ++by)
                    for (int bx = tx / 2; bx < (xEnd + 1) / 2; ++bx)
                        rgbaBlockToYuv420(frame.rgba8, planes, bx, by);
        },
        4);
    if (stopped) return cancelled();
    stats.traceMs = msSince(traceStart);

    addCutStats(cut, stats);
    if (stats.bricksBroken) stats.final = false;
    for (const auto& kv : context.bricks)
        stats.bytesResident += kv.second->payloadBytes();
    stats.timeMs = msSince(start);
    return stats;
}

} // namespace svr
