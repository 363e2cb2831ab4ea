#include "cuda/brick_loader.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace svr::cuda {

BrickLoader::BrickLoader(DeviceBrickPool* const pools[kMethodCount], unsigned threads, int device)
    : mDevice(device) {
    for (int m = 0; m < kMethodCount; ++m) mPools[m] = pools[m];
    std::size_t stagingBytes = 0;
    for (int m = 0; m < kMethodCount; ++m) stagingBytes = std::max(stagingBytes, mPools[m]->slotBytes());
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
    for (Worker& w : mWorkers) mThreads.emplace_back([this, &w] { work(w); });
}

BrickLoader::~BrickLoader() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
        mQueue.clear();
        mQueued.clear();
    }
    mWake.notify_all();
    for (auto& t : mThreads) t.join();
    for (Worker& w : mWorkers)
        if (w.stream) cudaStreamDestroy(w.stream);
}

int BrickLoader::request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame) {
    // Coarse levels first: they are the ancestors that stand in for everything still missing.
    std::stable_sort(keys.begin(), keys.end(),
                     [](const BrickKey& a, const BrickKey& b) { return a.level > b.level; });
    // The newest frame's needs go first: what an older frame wanted may no longer be in view.
    std::deque<Job> batch;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        for (const BrickKey& key : keys) {
            const std::uint64_t packed = key.pack();
            if (mPools[int(key.method)]->known(packed)) continue;
            auto queued = mQueued.find(packed);
            if (queued != mQueued.end()) {
                queued->second = std::max(queued->second, frame);
                for (auto it = mQueue.begin(); it != mQueue.end(); ++it)
                    if (it->key == key) {
                        mQueue.erase(it);
                        break;
                    }
            } else {
                mQueued.emplace(packed, frame);
            }
            batch.push_back(Job{key, frame, &provider});
        }
        mQueue.insert(mQueue.begin(), batch.begin(), batch.end());
    }
    const int queued = int(batch.size());
    if (queued) mWake.notify_all();
    return queued;
}

void BrickLoader::waitIdle() {
    std::unique_lock<std::mutex> lock(mMutex);
    mIdle.wait(lock, [this] { return mQueue.empty() && mBusy == 0; });
}

void BrickLoader::cancel() {
    std::unique_lock<std::mutex> lock(mMutex);
    mQueue.clear();
    mQueued.clear();
    mIdle.wait(lock, [this] { return mBusy == 0; });
    mError = nullptr;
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
            mQueue.pop_front();
            auto queued = mQueued.find(job.key.pack());
            if (queued != mQueued.end()) {
                job.frame = queued->second;
                mQueued.erase(queued);
            }
            ++mBusy;
        }
        try {
            load(job, worker);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mMutex);
            if (!mError) mError = std::current_exception();
        }
        {
            std::lock_guard<std::mutex> lock(mMutex);
            --mBusy;
            if (mQueue.empty() && mBusy == 0) mIdle.notify_all();
        }
    }
}

void BrickLoader::load(const Job& job, Worker& worker) {
    void* staging = worker.staging->data();
    cudaStream_t stream = worker.stream;
    DeviceBrickPool& pool = *mPools[int(job.key.method)];
    const std::uint64_t key = job.key.pack();
    const int slot = pool.reserve(key, job.frame);
    if (slot < 0) {
        if (!pool.known(key)) ++mNoRoom;
        return;
    }
    try {
        BrickPtr brick = job.provider->brick(job.key);
        const std::size_t voxels = brick->voxelCount();
        const bool split = job.key.method == Method::Split;
        const std::size_t bytes = voxels * (split ? sizeof(SplitVoxel) : sizeof(std::uint16_t));
        if (bytes > pool.slotBytes())
            throw Error("brick of " + std::to_string(bytes) + " bytes does not fit a pool slot of " +
                        std::to_string(pool.slotBytes()));
        if (split) {
            auto* out = static_cast<SplitVoxel*>(staging);
            if (brick->uniform) std::fill(out, out + voxels, makeUniformVoxel(brick->uniformValue));
            else std::memcpy(out, brick->split.data(), bytes);
        } else {
            auto* out = static_cast<std::uint16_t*>(staging);
            if (brick->uniform) std::fill(out, out + voxels, brick->uniformValue);
            else std::memcpy(out, brick->values.data(), bytes);
        }
        SVR_CUDA_CHECK(cudaMemcpyAsync(pool.slotPointer(slot), staging, bytes, cudaMemcpyHostToDevice, stream));
        SVR_CUDA_CHECK(cudaStreamSynchronize(stream));
        pool.finishLoad(slot);
        mBytesUploaded += bytes;
        ++mBricksUploaded;
    } catch (...) {
        pool.abortLoad(slot);
        throw;
    }
}

} // namespace svr::cuda
