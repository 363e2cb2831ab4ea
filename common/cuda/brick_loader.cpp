#include "cuda/brick_loader.h"

#include <algorithm>
#include <cstring>

#include "core/error.h"

namespace svr::cuda {

BrickLoader::BrickLoader(DeviceBrickPool* const pools[kMethodCount], unsigned threads) {
    for (int m = 0; m < kMethodCount; ++m) mPools[m] = pools[m];
    threads = std::max(1u, threads);
    for (unsigned i = 0; i < threads; ++i) mThreads.emplace_back([this] { work(); });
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
}

int BrickLoader::request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame) {
    // Coarse levels first: they are the ancestors that stand in for everything still missing.
    std::stable_sort(keys.begin(), keys.end(),
                     [](const BrickKey& a, const BrickKey& b) { return a.level > b.level; });
    // The newest frame's needs go first: what an older frame wanted may no longer be in view.
    std::deque<Job> batch;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mProvider = &provider;
        for (const BrickKey& key : keys) {
            if (mPools[int(key.method)]->known(key.pack()) || !mQueued.insert(key.pack()).second) continue;
            batch.push_back(Job{key, frame});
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
}

std::exception_ptr BrickLoader::takeError() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::exception_ptr e = mError;
    mError = nullptr;
    return e;
}

void BrickLoader::work() {
    std::size_t stagingBytes = 0;
    for (int m = 0; m < kMethodCount; ++m) stagingBytes = std::max(stagingBytes, mPools[m]->slotBytes());
    PinnedBuffer staging(stagingBytes);
    cudaStream_t stream = nullptr;
    SVR_CUDA_CHECK(cudaStreamCreateWithFlags(&stream, cudaStreamNonBlocking));
    for (;;) {
        Job job;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [this] { return mStop || !mQueue.empty(); });
            if (mStop) break;
            job = mQueue.front();
            mQueue.pop_front();
            mQueued.erase(job.key.pack());
            ++mBusy;
        }
        try {
            load(job, staging.data(), stream);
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
    cudaStreamDestroy(stream);
}

void BrickLoader::load(const Job& job, void* staging, cudaStream_t stream) {
    DeviceBrickPool& pool = *mPools[int(job.key.method)];
    const std::uint64_t key = job.key.pack();
    const int slot = pool.reserve(key, job.frame);
    if (slot < 0) {
        if (!pool.known(key)) ++mNoRoom;
        return;
    }
    try {
        BrickPtr brick = mProvider->brick(job.key);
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
