#include "cuda/cuda_renderer.h"

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <unordered_map>
#include <unordered_set>

#include "core/error.h"
#include "cuda/brick_loader.h"
#include "cuda/brick_pool.h"
#include "cuda/cuda_check.h"
#include "cuda/device_buffer.h"
#include "cuda/device_check.h"
#include "render/frame_plan.h"
#include "render/yuv.h"

namespace svr::cuda {

namespace {

constexpr int kTile = 8; // 8x8 pixels per block: neighbouring rays walk the same bricks
// The device budget's share for split bricks; nearest and linear (the baselines) halve the rest.
// Split bricks are 4x the bytes of nearest ones, so at this share the split pool holds as many
// bricks as each baseline's.
constexpr double kSplitShare = 0.6;

__global__ void rayCastKernel(RayCaster caster, int width, int height) {
    int x = blockIdx.x * kTile + threadIdx.x;
    int y = blockIdx.y * kTile + threadIdx.y;
    if (x >= width || y >= height) return;
    caster(y * width + x);
}

__global__ void yuvKernel(const std::uint8_t* rgba, YuvPlanes planes) {
    int bx = blockIdx.x * blockDim.x + threadIdx.x;
    int by = blockIdx.y * blockDim.y + threadIdx.y;
    if (bx >= (planes.width + 1) / 2 || by >= (planes.height + 1) / 2) return;
    rgbaBlockToYuv420(rgba, planes, bx, by);
}

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::size_t alignUp(std::size_t n) { return (n + 255) & ~std::size_t(255); }

class CudaEvent {
public:
    CudaEvent() { SVR_CUDA_CHECK(cudaEventCreate(&mEvent)); }
    ~CudaEvent() { cudaEventDestroy(mEvent); }
    CudaEvent(const CudaEvent&) = delete;
    CudaEvent& operator=(const CudaEvent&) = delete;
    cudaEvent_t get() const { return mEvent; }

private:
    cudaEvent_t mEvent = nullptr;
};

// One session: its stream, timing events, the frame's tables (staged in pinned memory, one
// upload) and its output scratch on the device.
struct CudaFrameContext : FrameContext {
    explicit CudaFrameContext(int device) {
        SVR_CUDA_CHECK(cudaSetDevice(device));
        SVR_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
        kernelStart = std::make_unique<CudaEvent>();
        kernelEnd = std::make_unique<CudaEvent>();
    }
    ~CudaFrameContext() override {
        if (stream) cudaStreamDestroy(stream);
    }
    void* stageTables(std::size_t bytes) {
        if (!staging || staging->bytes() < bytes)
            staging = std::make_unique<PinnedBuffer>(std::max<std::size_t>(bytes * 2, 64 << 10));
        tables.reserve(staging->bytes());
        return staging->data();
    }

    cudaStream_t stream = nullptr;
    std::unique_ptr<CudaEvent> kernelStart, kernelEnd;
    std::unique_ptr<PinnedBuffer> staging;
    DeviceBuffer<char> tables;
    DeviceBuffer<std::uint8_t> image;  // RGBA, unless the output is device RGBA
    DeviceBuffer<std::uint8_t> planes; // Y, Cb, Cr, unless the output is device planes
    DeviceBuffer<float> imageF;
};

class CudaRenderer : public Renderer {
public:
    explicit CudaRenderer(const CudaRendererOptions& options) : mOptions(options) {
        const int devices = deviceCount();
        if (devices == 0) throw CudaError("backend 'cuda': no CUDA device is available");
        if (options.device < 0 || options.device >= devices)
            throw CudaError("backend 'cuda': device " + std::to_string(options.device) + " does not exist (" +
                            std::to_string(devices) + " found)");
        SVR_CUDA_CHECK(cudaSetDevice(options.device));
    }
    ~CudaRenderer() override { mLoader.reset(); }

    const char* name() const override { return "cuda"; }

    std::unique_ptr<FrameContext> makeContext() override {
        return std::make_unique<CudaFrameContext>(mOptions.device);
    }

    HostBuffer allocateHost(std::size_t bytes) override {
        void* p = nullptr;
        SVR_CUDA_CHECK(cudaMallocHost(&p, std::max<std::size_t>(bytes, 1)));
        return HostBuffer(static_cast<std::uint8_t*>(p), bytes, [](std::uint8_t* q) { cudaFreeHost(q); });
    }

    void forget(const BrickProvider& provider) override {
        if (!mLoader) return;
        mLoader->cancel(provider);
        for (auto& p : mPools) p->forgetDataset(provider.datasetId());
    }

    using Renderer::render;
    RenderStats render(FrameContext& frameContext, BrickProvider& provider, const View& view,
                       const RenderOptions& options, const FrameOutput& output) override {
        auto start = std::chrono::steady_clock::now();
        validate(output, true);
        auto& context = dynamic_cast<CudaFrameContext&>(frameContext);
        SVR_CUDA_CHECK(cudaSetDevice(mOptions.device));
        ensurePools(provider);
        const LevelGeometry& geometry = provider.geometry();
        FramePlan plan = planFrame(provider, view, options, cachedStoredRange(provider, view.method));
        const std::uint64_t frame = ++mFrame;
        const std::uint64_t dataset = provider.datasetId();
        DeviceBrickPool& pool = *mPools[int(view.method)];

        RenderStats stats;
        stats.tolerance = view.tolerance;
        // Slots this frame pinned (by packed key): no load evicts them until it has drawn.
        std::unordered_map<std::uint64_t, int> pinned;
        struct Unpin {
            DeviceBrickPool& pool;
            std::unordered_map<std::uint64_t, int>& pinned;
            ~Unpin() {
                std::vector<int> slots;
                slots.reserve(pinned.size());
                for (const auto& kv : pinned) slots.push_back(kv.second);
                pool.unpin(slots);
            }
        } unpin{pool, pinned};
        auto cancelled = [&] {
            stats.cancelled = true;
            stats.final = false;
            stats.timeMs = msSince(start);
            return stats;
        };

        // The ideal cut says which bricks this view needs; ask for the ones not resident.
        Cut cut;
        std::uint64_t uploadedBefore = 0, bricksBefore = 0;
        if (plan.hasData) {
            cut = buildCut(provider, plan.tf, plan.camera, plan.cutParams);
            std::vector<BrickKey> wanted = missingWithAncestors(provider, cut, geometry, frame, pool,
                                                                pinned, stats);
            stats.cutMs = msSince(start);
            auto fetchStart = std::chrono::steady_clock::now();
            uploadedBefore = mLoader->bytesUploaded();
            bricksBefore = mLoader->bricksUploaded();
            if (!wanted.empty()) mLoader->request(provider, wanted, frame);
            if (!wanted.empty() && options.waitForBricks &&
                !mLoader->waitFor(provider, wanted, options.cancel))
                return cancelled();
            if (std::exception_ptr e = mLoader->takeError()) std::rethrow_exception(e);
            if (!wanted.empty() || stats.bricksBroken) {
                // Redo the cut with what is resident: missing bricks drawn from ancestors.
                CutParams params = plan.cutParams;
                params.available = [&](const BrickKey& key) {
                    if (pinned.count(key.pack())) return true;
                    int slot = pool.acquire(PoolKey{dataset, key.pack()}, frame, true);
                    if (slot < 0) return false;
                    pinned.emplace(key.pack(), slot);
                    return true;
                };
                cut = buildCut(provider, plan.tf, plan.camera, params);
            }
            stats.fetchMs = msSince(fetchStart);
        }
        if (options.cancel && options.cancel->cancelled()) return cancelled();

        // The frame's tables in one pinned block, uploaded at once: cut nodes, slot -> brick
        // pointers, TF entries.
        const std::size_t slots = cut.slots.size();
        const auto& tfEntries = plan.tf.entries();
        const std::size_t nodesAt = 0;
        const std::size_t splitAt = alignUp(nodesAt + cut.nodes.size() * sizeof(CutNode));
        const std::size_t valueAt = alignUp(splitAt + slots * sizeof(void*));
        const std::size_t tfAt = alignUp(valueAt + slots * sizeof(void*));
        const auto& tfIntegral = plan.tf.integral();
        const std::size_t integralAt = alignUp(tfAt + tfEntries.size() * sizeof(TfEntry));
        const std::size_t tableBytes = integralAt + tfIntegral.size() * sizeof(TfEntry);
        char* h_tables = static_cast<char*>(context.stageTables(tableBytes));
        char* d_tables = context.tables.data();
        std::memcpy(h_tables + nodesAt, cut.nodes.data(), cut.nodes.size() * sizeof(CutNode));
        auto* h_split = reinterpret_cast<const SplitVoxel**>(h_tables + splitAt);
        auto* h_value = reinterpret_cast<const std::uint16_t**>(h_tables + valueAt);
        int apron = -1;
        for (std::size_t i = 0; i < slots; ++i) {
            auto found = pinned.find(cut.slots[i].pack());
            if (found == pinned.end()) throw Error("internal: the cut references a brick that is not pinned");
            const int slot = found->second;
            const SlotInfo info = pool.info(slot);
            if (info.edge != geometry.brickEdge)
                throw Error("internal: a pool slot holds a brick of another edge");
            if (apron < 0) apron = info.apron;
            if (info.apron != apron) throw Error("bricks of one method have different aprons");
            void* d_brick = pool.slotPointer(slot);
            h_split[i] = view.method == Method::Split ? static_cast<const SplitVoxel*>(d_brick) : nullptr;
            h_value[i] = view.method == Method::Split ? nullptr : static_cast<const std::uint16_t*>(d_brick);
            stats.cutBytes += pool.slotBytes();
        }
        std::memcpy(h_tables + tfAt, tfEntries.data(), tfEntries.size() * sizeof(TfEntry));
        std::memcpy(h_tables + integralAt, tfIntegral.data(), tfIntegral.size() * sizeof(TfEntry));
        SVR_CUDA_CHECK(cudaMemcpyAsync(d_tables, h_tables, tableBytes, cudaMemcpyHostToDevice, context.stream));

        // Outputs: the caller's device memory, or the context's scratch copied home after.
        const int w = view.width, h = view.height;
        const std::size_t pixels = std::size_t(w) * std::size_t(h);
        const bool device = output.memory == MemoryKind::Device;
        const bool yuv = output.format == PixelFormat::Yuv420;
        std::uint8_t* d_rgba = output.rgba;
        if (!device || yuv) {
            context.image.reserve(pixels * 4);
            d_rgba = context.image.data();
        }
        const std::size_t lumaSize = lumaBytes(w, h), chromaSize = chromaBytes(w, h);
        YuvPlanes d_planes{output.planes[0], output.planes[1], output.planes[2], w, h};
        if (yuv && !device) {
            context.planes.reserve(lumaSize + 2 * chromaSize);
            d_planes.y = context.planes.data();
            d_planes.cb = d_planes.y + lumaSize;
            d_planes.cr = d_planes.cb + chromaSize;
        }
        float* d_rgbaF = nullptr;
        if (output.rgbaF) {
            context.imageF.reserve(pixels * 4);
            d_rgbaF = context.imageF.data();
        }

        RenderFrame f = frameTemplate(plan, view, geometry.brickEdge, apron < 0 ? 0 : apron);
        f.tf.entries = reinterpret_cast<const TfEntry*>(d_tables + tfAt);
        f.tf.integral = reinterpret_cast<const TfEntry*>(d_tables + integralAt);
        f.nodes = reinterpret_cast<const CutNode*>(d_tables + nodesAt);
        f.nodeCount = int(cut.nodes.size());
        f.splitBricks = reinterpret_cast<const SplitVoxel* const*>(d_tables + splitAt);
        f.valueBricks = reinterpret_cast<const std::uint16_t* const*>(d_tables + valueAt);
        f.rgba8 = d_rgba;
        f.rgbaF = d_rgbaF;

        dim3 block(kTile, kTile);
        dim3 grid((w + kTile - 1) / kTile, (h + kTile - 1) / kTile);
        SVR_CUDA_CHECK(cudaEventRecord(context.kernelStart->get(), context.stream));
        rayCastKernel<<<grid, block, 0, context.stream>>>(RayCaster{f}, w, h);
        SVR_CUDA_CHECK_LAUNCH();
        SVR_CUDA_CHECK(cudaEventRecord(context.kernelEnd->get(), context.stream));
        if (yuv) {
            dim3 yuvBlock(16, 16);
            dim3 yuvGrid(((w + 1) / 2 + 15) / 16, ((h + 1) / 2 + 15) / 16);
            yuvKernel<<<yuvGrid, yuvBlock, 0, context.stream>>>(d_rgba, d_planes);
            SVR_CUDA_CHECK_LAUNCH();
        }
        if (!device) {
            if (yuv) {
                copyHome(output.planes[0], d_planes.y, lumaSize, context.stream);
                copyHome(output.planes[1], d_planes.cb, chromaSize, context.stream);
                copyHome(output.planes[2], d_planes.cr, chromaSize, context.stream);
            } else {
                copyHome(output.rgba, d_rgba, pixels * 4, context.stream);
            }
        }
        if (output.rgbaF) copyHome(output.rgbaF, d_rgbaF, pixels * 4 * sizeof(float), context.stream);
        SVR_CUDA_CHECK(cudaStreamSynchronize(context.stream));
        float kernelMs = 0.f;
        SVR_CUDA_CHECK(cudaEventElapsedTime(&kernelMs, context.kernelStart->get(), context.kernelEnd->get()));

        addCutStats(cut, stats);
        if (stats.bricksBroken) stats.final = false;
        stats.traceMs = kernelMs;
        // Loads finished while this frame ran (of any session: the loader is shared).
        stats.bricksLoaded = std::int64_t(mLoader->bricksUploaded() - bricksBefore);
        stats.bytesUploaded = mLoader->bytesUploaded() - uploadedBefore;
        for (auto& p : mPools) stats.bytesResident += p->residentBytes();
        stats.timeMs = msSince(start);
        return stats;
    }

private:
    static void copyHome(void* h_dst, const void* d_src, std::size_t bytes, cudaStream_t stream) {
        SVR_CUDA_CHECK(cudaMemcpyAsync(h_dst, d_src, bytes, cudaMemcpyDeviceToHost, stream));
    }

    // The cut's bricks and all their ancestors that are not resident (and not broken); the
    // resident ones are pinned for this frame and marked wanted by it, so no load evicts them.
    // Ancestors are what a frame draws while finer bricks are still on their way (and the
    // loader sends coarse levels first) or when a brick is broken.
    std::vector<BrickKey> missingWithAncestors(const BrickProvider& provider, const Cut& cut,
                                               const LevelGeometry& geometry, std::uint64_t frame,
                                               DeviceBrickPool& pool,
                                               std::unordered_map<std::uint64_t, int>& pinned,
                                               RenderStats& stats) {
        const std::uint64_t dataset = provider.datasetId();
        std::vector<BrickKey> wanted;
        std::unordered_set<std::uint64_t> seen;
        for (BrickKey key : cut.slots) {
            for (bool first = true;; first = false) {
                const std::uint64_t packed = key.pack();
                if (!seen.insert(packed).second) break;
                // A uniform ancestor stands in with its value alone (cut.cpp makeLeaf): no
                // payload, and nothing above it is needed for this brick.
                if (!first && provider.node(key).uniform()) break;
                const PoolKey pk{dataset, packed};
                const int slot = pool.acquire(pk, frame, true);
                if (slot >= 0) pinned.emplace(packed, slot);
                else if (std::string why; mLoader->broken(pk, &why)) {
                    ++stats.bricksBroken;
                    if (stats.problem.empty()) stats.problem = why;
                } else {
                    wanted.push_back(key);
                }
                if (key.level + 1 >= geometry.levelCount) break;
                key = BrickKey{key.method, std::uint8_t(key.level + 1), key.x / 2, key.y / 2, key.z / 2};
            }
        }
        return wanted;
    }

    // The pools and the loader, made on first use with slots for the first dataset's bricks;
    // datasets with bricks up to that size share them.
    void ensurePools(const BrickProvider& provider) {
        const int edge = provider.geometry().brickEdge;
        std::lock_guard<std::mutex> lock(mPoolsMutex);
        if (!mLoader) {
            const std::size_t voxels = std::size_t(edge) * edge * edge;
            const std::size_t apronVoxels = std::size_t(edge + 2) * (edge + 2) * (edge + 2);
            const std::uint64_t budget = mOptions.poolBytes;
            mPools[int(Method::Split)] = std::make_unique<DeviceBrickPool>(
                voxels * sizeof(SplitVoxel), std::size_t(budget * kSplitShare));
            // Value slots hold a brick with its one-voxel apron (the store serves nearest and
            // linear bricks with one); a brick without fits them too.
            mPools[int(Method::Nearest)] = std::make_unique<DeviceBrickPool>(
                apronVoxels * sizeof(std::uint16_t), std::size_t(budget * (1 - kSplitShare) / 2));
            mPools[int(Method::Linear)] = std::make_unique<DeviceBrickPool>(
                apronVoxels * sizeof(std::uint16_t), std::size_t(budget * (1 - kSplitShare) / 2));
            DeviceBrickPool* raw[kMethodCount] = {mPools[0].get(), mPools[1].get(), mPools[2].get()};
            mLoader = std::make_unique<BrickLoader>(raw, mOptions.loaderThreads, mOptions.device);
            mEdge = edge;
        }
        if (edge > mEdge)
            throw Error("backend 'cuda': this dataset's " + std::to_string(edge) +
                        "^3 bricks do not fit the pool's slots, made for " + std::to_string(mEdge) +
                        "^3 bricks (use a renderer per brick size)");
    }

    CudaRendererOptions mOptions;
    std::mutex mPoolsMutex;
    std::unique_ptr<DeviceBrickPool> mPools[kMethodCount];
    std::unique_ptr<BrickLoader> mLoader;
    int mEdge = 0;
    std::atomic<std::uint64_t> mFrame{0};
};

} // namespace

std::unique_ptr<Renderer> makeCudaRenderer(const CudaRendererOptions& options) {
    return std::make_unique<CudaRenderer>(options);
}

std::unique_ptr<Renderer> makeCudaRenderer() {
    CudaRendererOptions options;
    if (const char* mb = std::getenv("SVR_CUDA_POOL_MB")) {
        char* end = nullptr;
        unsigned long long v = std::strtoull(mb, &end, 10);
        if (end == mb || *end || v == 0) throw Error("SVR_CUDA_POOL_MB must be a positive number of MB");
        options.poolBytes = v << 20;
    }
    return std::make_unique<CudaRenderer>(options);
}

} // namespace svr::cuda
