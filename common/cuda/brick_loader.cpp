#include "cuda/brick_loader.h"

#include <algorithm>
#include <chrono>
#include <cstring>

#include "core/error.h"
#include "cuda/cuda_check.h"

namespace svr::cuda {

BrickLoader::BrickLoader(DeviceBrickPool* const pools[kMethodCount], unsigned threads, int device)
    : mDevice(device) {
    for (int m = 0; m < kMethodCount; ++m)
        mPools[m] = pools[m];
    std::size_t stagingBytes = 0;
    for (int m = 0; m < kMethodCount; ++m)
        stagingBytes = std::max(stagingBytes, mPools[m]->slotBytes());
    mWorkers.resize(std::max(1u, threads));
    try {
        for (Worker& w : mWorkers) {
            w.staging = std::make_unique<PinnedBuffer>(stagingBytes);
            SVR_CUDA_CHECK(cudaStreamCreateWithFlags(&w.stream, cudaStreamNonBlocking));
        }
    } catch (...) {
        for (Worker& w : mWorkers)
            if (w.stream) cudaStreamDestroy(w.stream);
        throw;
    }
    for (Worker& w : mWorkers)
        mThreads.emplace_back([this, &w] { work(w); });
}

BrickLoader::~BrickLoader() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
        mQueue.clear();
        mQueued.clear();
    }
    mWake.notify_all();
    for (auto& t : mThreads)
        t.join();
    for (Worker& w : mWorkers)
        if (w.stream) cudaStreamDestroy(w.stream);
}

int BrickLoader::request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame) {
    // Coarse levels first: they are the ancestors that stand in for everything still missing.
    std::stable_sort(keys.begin(), keys.end(),
                     [](const BrickKey& a, const BrickKey& b) { return a.level > b.level; });
    const std::uint64_t dataset = provider.datasetId();
    int queued = 0;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        // The newest frame's needs go first: what an older frame wanted may no longer be in view.
        auto front = mQueue.begin();
        for (const BrickKey& key : keys) {
            const PoolKey pk{dataset, key.pack()};
            if (mBroken.count(pk) || mLoading.count(pk)) continue;
            if (mPools[int(key.method)]->known(pk)) continue;
            auto found = mQueued.find(pk);
            if (found != mQueued.end()) {
                Job& job = *found->second;
                job.frame = std::max(job.frame, frame);
                if (found->second == front) ++front;
                mQueue.splice(front, mQueue, found->second);
            } else {
                auto it = mQueue.insert(front, Job{key, pk, frame, &provider});
                mQueued.emplace(pk, it);
            }
            ++queued;
        }
    }
    if (queued) mWake.notify_all();
    return queued;
}

bool BrickLoader::pending(const PoolKey& key) const {
    return mQueued.count(key) != 0 || mLoading.count(key) != 0;
}

bool BrickLoader::waitFor(const BrickProvider& provider, const std::vector<BrickKey>& keys,
                          const CancelToken* cancel) {
    const std::uint64_t dataset = provider.datasetId();
    std::unique_lock<std::mutex> lock(mMutex);
    // Keys finish roughly in order, so the scan resumes where it stopped.
    std::size_t i = 0;
    for (;;) {
        while (i < keys.size() && !pending(PoolKey{dataset, keys[i].pack()}))
            ++i;
        if (i == keys.size()) return true;
        if (cancel && cancel->cancelled()) return false;
        if (mError) return true; // the renderer rethrows it
        // A token cannot wake us: look at it every millisecond.
        mProgress.wait_for(lock, std::chrono::milliseconds(1));
    }
}

void BrickLoader::cancel(const BrickProvider& provider) {
    const std::uint64_t dataset = provider.datasetId();
    std::unique_lock<std::mutex> lock(mMutex);
    for (auto it = mQueue.begin(); it != mQueue.end();) {
        if (it->poolKey.dataset == dataset) {
            mQueued.erase(it->poolKey);
            it = mQueue.erase(it);
        } else {
            ++it;
        }
    }
    mProgress.wait(lock, [&] { return mLoadingPerDataset.count(dataset) == 0; });
    for (auto it = mBroken.begin(); it != mBroken.end();)
        it = it->first.dataset == dataset ? mBroken.erase(it) : std::next(it);
}

bool BrickLoader::broken(const PoolKey& key, std::string* why) const {
    std::lock_guard<std::mutex> lock(mMutex);
    auto found = mBroken.find(key);
    if (found == mBroken.end()) return false;
    if (why) *why = found->second;
    return true;
}

std::exception_ptr BrickLoader::takeError() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::exception_ptr e = mError;
    mError = nullptr;
    return e;
}

void BrickLoader::work(Worker& worker) {
    // The current device is per thread.
    if (cudaSetDevice(mDevice) != cudaSuccess) cudaGetLastError();
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [this] { return mStop || !mQueue.empty(); });
            if (mStop) break;
            job = mQueue.front();
            mQueued.erase(job.poolKey);
            mQueue.pop_front();
            ++mLoading[job.poolKey];
            ++mLoadingPerDataset[job.poolKey.dataset];
        }
        std::string brokenWhy;
        std::exception_ptr fatal;
        try {
            load(job, worker);
        } catch (const CudaError&) {
            fatal = std::current_exception();
        } catch (const std::exception& e) {
            brokenWhy = e.what();
            if (brokenWhy.empty()) brokenWhy = "the brick could not be loaded";
        } catch (...) {
            brokenWhy = "the brick could not be loaded";
        }
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (!brokenWhy.empty()) mBroken.emplace(job.poolKey, brokenWhy);
            if (fatal && !mError) mError = fatal;
            if (--mLoading[job.poolKey] == 0) mLoading.erase(job.poolKey);
            if (--mLoadingPerDataset[job.poolKey.dataset] == 0)
                mLoadingPerDataset.erase(job.poolKey.dataset);
        }
        mProgress.notify_all();
    }
}

void BrickLoader::load(const Job& job, Worker& worker) {
    void* staging = worker.staging->data();
    cudaStream_t stream = worker.stream;
    DeviceBrickPool& pool = *mPools[int(job.key.method)];
    const int slot = pool.reserve(job.poolKey, job.frame);
    if (slot < 0) {
        if (!pool.known(job.poolKey)) ++mNoRoom;
        return;
    }
    try {
        BrickPtr brick = job.provider->brick(job.key);
        if (!brick) throw Error("the provider returned no brick");
        const int edge = job.provider->geometry().brickEdge;
        if (brick->edge != edge)
            throw Error("brick edge " + std::to_string(brick->edge) +
                        " differs from the dataset's " + std::to_string(edge));
        const std::size_t voxels = brick->voxelCount();
        const bool split = job.key.method == Method::Split;
        const std::size_t bytes = voxels * (split ? sizeof(SplitVoxel) : sizeof(std::uint16_t));
        if (bytes > pool.slotBytes())
            throw Error("brick of " + std::to_string(bytes) +
                        " bytes does not fit a pool slot of " + std::to_string(pool.slotBytes()) +
                        " (a renderer made for smaller bricks)");
        if (split) {
            auto* out = static_cast<SplitVoxel*>(staging);
            if (brick->uniform)
                std::fill(out, out + voxels, makeUniformVoxel(brick->uniformValue));
            else if (brick->split.size() != voxels)
                throw Error("split brick payload has the wrong size");
            else
                std::memcpy(out, brick->split.data(), bytes);
        } else {
            auto* out = static_cast<std::uint16_t*>(staging);
            if (brick->uniform)
                std::fill(out, out + voxels, brick->uniformValue);
            else if (brick->values.size() != voxels)
                throw Error("value brick payload has the wrong size");
            else
                std::memcpy(out, brick->values.data(), bytes);
        }
        SVR_CUDA_CHECK(cudaMemcpyAsync(pool.slotPointer(slot), staging, bytes,
                                       cudaMemcpyHostToDevice, stream));
        SVR_CUDA_CHECK(cudaStreamSynchronize(stream));
        pool.finishLoad(slot, SlotInfo{brick->edge, brick->apron});
        mBytesUploaded += bytes;
        ++mBricksUploaded;
    } catch (...) {
        pool.abortLoad(slot);
        throw;
    }
}

} // namespace svr::cuda
