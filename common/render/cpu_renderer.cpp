#include "render/cpu_renderer.h"

#include <atomic>
#include <chrono>

#include "core/error.h"
#include "render/cut.h"
#include "render/ray_caster.h"

namespace svr {

namespace {

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

constexpr int kTile = 8;

} // namespace

CpuRenderer::CpuRenderer(unsigned threads) : mPool(threads) {}

RenderResult CpuRenderer::render(BrickProvider& provider, const View& view,
                                 const RenderOptions& options) {
    std::lock_guard<std::mutex> lock(mMutex);
    validate(view, "view");
    auto start = std::chrono::steady_clock::now();
    const VolumeInfo& volume = provider.volume();
    const LevelGeometry& geometry = provider.geometry();
    if (&provider != mLastProvider) {
        mBricks.clear();
        mLastProvider = &provider;
        ValueRange range = storedValueRange(provider, view.method);
        mRangeLo = range.lo;
        mRangeHi = range.hi;
    }

    RenderResult result;
    RenderStats& stats = result.stats;
    stats.tolerance = view.tolerance;
    result.image.width = view.width;
    result.image.height = view.height;
    std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
    result.image.rgba.assign(pixels * 4, 0);
    if (options.floatImage) result.image.rgbaF.assign(pixels * 4, 0.f);

    NodeInfo root;
    if (geometry.levelCount > 0)
        root = provider.node(BrickKey{view.method, std::uint8_t(geometry.levelCount - 1), 0, 0, 0});
    TransferFunction tf(view.transferFunction, volume, mRangeLo, mRangeHi);
    Camera camera = Camera::make(view.camera, view.width, view.height);

    Vec3 spacing(float(volume.spacing[0]), float(volume.spacing[1]), float(volume.spacing[2]));
    Vec3 invSpacing = Vec3(1.f) / spacing;
    CutParams params;
    params.method = view.method;
    params.tolerance = view.tolerance;
    params.clip = view.clip ? Box{view.clipBox.lo * invSpacing, view.clipBox.hi * invSpacing}
                            : Box{Vec3(-kInfinity), Vec3(kInfinity)};
    params.skipEmpty = options.skipEmpty;
    Cut cut = root.exists() ? buildCut(provider, tf, camera, params) : Cut{};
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
    RenderFrame frame;
    frame.camera = camera;
    frame.tf = tf.view();
    frame.lighting = view.lighting;
    frame.method = view.method;
    frame.nodes = cut.nodes.data();
    frame.nodeCount = int(cut.nodes.size());
    frame.splitBricks = splitTable.data();
    frame.valueBricks = valueTable.data();
    frame.brickEdge = geometry.brickEdge;
    frame.apron = apron < 0 ? 0 : apron;
    frame.invSpacing = invSpacing;
    frame.minSpacing = minComponent(spacing);
    frame.background = view.background;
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

    stats.levelHistogram = cut.levelHistogram;
    stats.cutNodes = std::int64_t(cut.nodes.size());
    stats.leaves = cut.leaves;
    stats.bricksUsed = std::int64_t(cut.slots.size()) + cut.uniformLeaves;
    stats.bricksMissing = cut.missing;
    stats.bricksLoaded = loaded;
    for (const auto& kv : mBricks) stats.bytesResident += kv.second->payloadBytes();
    stats.final = cut.missing == 0;
    stats.timeMs = msSince(start);
    return result;
}

} // namespace svr
