#include "cuda/cuda_renderer.h"

#include <chrono>
#include <cstdlib>
#include <mutex>
#include <unordered_set>

#include "core/error.h"
#include "cuda/brick_loader.h"
#include "cuda/brick_pool.h"
#include "cuda/cuda_check.h"
#include "cuda/device_buffer.h"
#include "cuda/device_check.h"
#include "render/frame_plan.h"

namespace svr::cuda {

namespace {

constexpr int kTile = 8; // 8x8 pixels per block: neighbouring rays walk the same bricks

__global__ void rayCastKernel(RayCaster caster, int width, int height) {
    int x = blockIdx.x * kTile + threadIdx.x;
    int y = blockIdx.y * kTile + threadIdx.y;
    if (x >= width || y >= height) return;
    caster(y * width + x);
}

double msSince(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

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

class CudaRenderer : public Renderer {
public:
    explicit CudaRenderer(const CudaRendererOptions& options) : mOptions(options) {
        const int devices = deviceCount();
        if (devices == 0) throw CudaError("backend 'cuda': no CUDA device is available");
        if (options.device < 0 || options.device >= devices)
            throw CudaError("backend 'cuda': device " + std::to_string(options.device) + " does not exist (" +
                            std::to_string(devices) + " found)");
        SVR_CUDA_CHECK(cudaSetDevice(options.device));
        SVR_CUDA_CHECK(cudaStreamCreateWithFlags(&mStream, cudaStreamNonBlocking));
        // Events belong to the current device: made after cudaSetDevice.
        mKernelStart = std::make_unique<CudaEvent>();
        mKernelEnd = std::make_unique<CudaEvent>();
    }

    void forget(const BrickProvider& provider) override {
        std::lock_guard<std::mutex> lock(mMutex);
        if (&provider != mProvider) return;
        if (mLoader) mLoader->cancel();
        for (auto& p : mPools)
            if (p) p->clear();
        mProvider = nullptr;
        mRangeMethod = -1;
    }
    ~CudaRenderer() override {
        mLoader.reset();
        if (mStream) cudaStreamDestroy(mStream);
    }

    const char* name() const override { return "cuda"; }

    RenderResult render(BrickProvider& provider, const View& view, const RenderOptions& options) override {
        std::lock_guard<std::mutex> lock(mMutex);
        auto start = std::chrono::steady_clock::now();
        SVR_CUDA_CHECK(cudaSetDevice(mOptions.device));
        bindProvider(provider, view.method);
        const LevelGeometry& geometry = provider.geometry();
        FramePlan plan = planFrame(provider, view, options, mRange);
        const std::uint64_t frame = ++mFrame;
        const std::uint64_t uploadedBefore = mLoader->bytesUploaded();

        RenderResult result;
        RenderStats& stats = result.stats;
        stats.tolerance = view.tolerance;

        // The ideal cut says which bricks this view needs; ask for the ones not resident.
        Cut cut;
        if (plan.hasData) {
            cut = buildCut(provider, plan.tf, plan.camera, plan.cutParams);
            std::vector<BrickKey> wanted = missingWithAncestors(provider, cut, geometry, frame);
            stats.cutMs = msSince(start);
            auto fetchStart = std::chrono::steady_clock::now();
            if (!wanted.empty()) mLoader->request(provider, wanted, frame);
            if (!wanted.empty() && options.waitForBricks) mLoader->waitIdle();
            rethrowLoaderError(); // a brick of this dataset that failed to load, now or before
            if (!wanted.empty()) {
                // Redo the cut with what is resident: missing bricks drawn from ancestors.
                CutParams params = plan.cutParams;
                params.available = [this, frame](const BrickKey& key) {
                    return pool(key).residentSlot(key.pack(), frame) >= 0;
                };
                cut = buildCut(provider, plan.tf, plan.camera, params);
            }
            stats.fetchMs = msSince(fetchStart);
        }

        // Device tables: cut nodes, slot -> brick pointers, TF entries.
        std::vector<const SplitVoxel*> splitTable(cut.slots.size(), nullptr);
        std::vector<const std::uint16_t*> valueTable(cut.slots.size(), nullptr);
        for (std::size_t i = 0; i < cut.slots.size(); ++i) {
            const BrickKey& key = cut.slots[i];
            int slot = pool(key).residentSlot(key.pack(), frame);
            if (slot < 0) throw Error("internal: the cut references a brick that is not resident");
            void* d_brick = pool(key).slotPointer(slot);
            if (key.method == Method::Split) splitTable[i] = static_cast<const SplitVoxel*>(d_brick);
            else valueTable[i] = static_cast<const std::uint16_t*>(d_brick);
        }
        upload(mNodes, cut.nodes.data(), cut.nodes.size());
        upload(mSplitTable, splitTable.data(), splitTable.size());
        upload(mValueTable, valueTable.data(), valueTable.size());
        upload(mTf, plan.tf.entries().data(), plan.tf.entries().size());

        const std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
        mImage.reserve(pixels * 4);
        if (options.floatImage) mImageF.reserve(pixels * 4);

        const int apron = view.method == Method::Linear ? 1 : 0;
        RenderFrame f = frameTemplate(plan, view, geometry.brickEdge, apron);
        f.tf.entries = mTf.data();
        f.nodes = mNodes.data();
        f.nodeCount = int(cut.nodes.size());
        f.splitBricks = mSplitTable.data();
        f.valueBricks = mValueTable.data();
        f.rgba8 = mImage.data();
        f.rgbaF = options.floatImage ? mImageF.data() : nullptr;

        dim3 block(kTile, kTile);
        dim3 grid((view.width + kTile - 1) / kTile, (view.height + kTile - 1) / kTile);
        SVR_CUDA_CHECK(cudaEventRecord(mKernelStart->get(), mStream));
        rayCastKernel<<<grid, block, 0, mStream>>>(RayCaster{f}, view.width, view.height);
        SVR_CUDA_CHECK_LAUNCH();
        SVR_CUDA_CHECK(cudaEventRecord(mKernelEnd->get(), mStream));

        result.image.width = view.width;
        result.image.height = view.height;
        result.image.rgba.resize(pixels * 4);
        SVR_CUDA_CHECK(cudaMemcpyAsync(result.image.rgba.data(), mImage.data(), pixels * 4,
                                       cudaMemcpyDeviceToHost, mStream));
        if (options.floatImage) {
            result.image.rgbaF.resize(pixels * 4);
            SVR_CUDA_CHECK(cudaMemcpyAsync(result.image.rgbaF.data(), mImageF.data(),
                                           pixels * 4 * sizeof(float), cudaMemcpyDeviceToHost, mStream));
        }
        SVR_CUDA_CHECK(cudaStreamSynchronize(mStream));
        float kernelMs = 0.f;
        SVR_CUDA_CHECK(cudaEventElapsedTime(&kernelMs, mKernelStart->get(), mKernelEnd->get()));

        addCutStats(cut, stats);
        stats.traceMs = kernelMs;
        stats.bricksLoaded = std::int64_t(mLoader->bricksUploaded() - mBricksBefore);
        mBricksBefore = mLoader->bricksUploaded();
        stats.bytesUploaded = mLoader->bytesUploaded() - uploadedBefore;
        for (const BrickKey& key : cut.slots)
            stats.cutBytes += pool(key).slotBytes();
        for (auto& p : mPools)
            if (p) stats.bytesResident += p->residentBytes();
        stats.timeMs = msSince(start);
        return result;
    }

private:
    DeviceBrickPool& pool(const BrickKey& key) { return *mPools[int(key.method)]; }

    // The cut's bricks and all their ancestors that are not resident; the resident ones are
    // marked used by this frame so no load evicts them. Ancestors are what a frame draws while
    // finer bricks are still on their way (and the loader sends coarse levels first).
    std::vector<BrickKey> missingWithAncestors(const BrickProvider& provider, const Cut& cut,
                                               const LevelGeometry& geometry, std::uint64_t frame) {
        std::vector<BrickKey> wanted;
        std::unordered_set<std::uint64_t> seen;
        for (BrickKey key : cut.slots) {
            for (bool first = true;; first = false) {
                if (!seen.insert(key.pack()).second) break;
                // A uniform ancestor stands in with its value alone (cut.cpp makeLeaf): no
                // payload, and nothing above it is needed for this brick.
                if (!first && provider.node(key).uniform()) break;
                if (pool(key).residentSlot(key.pack(), frame) < 0) wanted.push_back(key);
                if (key.level + 1 >= geometry.levelCount) break;
                key = BrickKey{key.method, std::uint8_t(key.level + 1), key.x / 2, key.y / 2, key.z / 2};
            }
        }
        return wanted;
    }

    template <typename T>
    void upload(DeviceBuffer<T>& buffer, const T* h_data, std::size_t count) {
        buffer.reserve(std::max<std::size_t>(count, 1));
        if (count)
            SVR_CUDA_CHECK(cudaMemcpyAsync(buffer.data(), h_data, count * sizeof(T),
                                           cudaMemcpyHostToDevice, mStream));
    }

    void rethrowLoaderError() {
        if (std::exception_ptr e = mLoader->takeError()) std::rethrow_exception(e);
    }

    // A new dataset empties the pools; the pools and the loader are made on first use.
    void bindProvider(BrickProvider& provider, Method method) {
        if (!mLoader) {
            const int edge = provider.geometry().brickEdge;
            const std::size_t voxels = std::size_t(edge) * edge * edge;
            const std::size_t apronVoxels = std::size_t(edge + 2) * (edge + 2) * (edge + 2);
            mPools[int(Method::Split)] = std::make_unique<DeviceBrickPool>(voxels * sizeof(SplitVoxel), mOptions.poolBytes);
            mPools[int(Method::Nearest)] = std::make_unique<DeviceBrickPool>(voxels * sizeof(std::uint16_t), mOptions.poolBytes);
            mPools[int(Method::Linear)] = std::make_unique<DeviceBrickPool>(apronVoxels * sizeof(std::uint16_t), mOptions.poolBytes);
            mEdge = edge;
            DeviceBrickPool* raw[kMethodCount] = {mPools[0].get(), mPools[1].get(), mPools[2].get()};
            mLoader = std::make_unique<BrickLoader>(raw, mOptions.loaderThreads, mOptions.device);
        }
        if (&provider != mProvider) {
            mLoader->cancel();
            if (provider.geometry().brickEdge != mEdge)
                throw Error("backend 'cuda': datasets with different brick sizes need separate renderers");
            for (auto& p : mPools) p->clear();
            mProvider = &provider;
            mRangeMethod = -1;
        }
        if (mRangeMethod != int(method)) {
            mRange = storedValueRange(provider, method);
            mRangeMethod = int(method);
        }
    }

    CudaRendererOptions mOptions;
    std::mutex mMutex;
    cudaStream_t mStream = nullptr;
    std::unique_ptr<DeviceBrickPool> mPools[kMethodCount];
    std::unique_ptr<BrickLoader> mLoader;
    const BrickProvider* mProvider = nullptr;
    int mEdge = 0;
    int mRangeMethod = -1;
    ValueRange mRange;
    std::uint64_t mFrame = 0;
    std::uint64_t mBricksBefore = 0;
    DeviceBuffer<CutNode> mNodes;
    DeviceBuffer<const SplitVoxel*> mSplitTable;
    DeviceBuffer<const std::uint16_t*> mValueTable;
    DeviceBuffer<TfEntry> mTf;
    DeviceBuffer<std::uint8_t> mImage;
    DeviceBuffer<float> mImageF;
    std::unique_ptr<CudaEvent> mKernelStart, mKernelEnd;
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
