// Background brick loading for the CUDA backend: worker threads take keys (coarsest level
// first), get the decoded brick from the provider (LZO decoding happens there, on these CPU
// threads), copy it into their pinned staging buffer and upload it into a pool slot on their
// own stream. A brick becomes usable once its upload has completed. Frames never wait unless
// they ask to (waitIdle).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <unordered_set>
#include <vector>

#include "cuda/brick_pool.h"
#include "octree/brick_provider.h"

namespace svr::cuda {

class BrickLoader {
public:
    // pools[m]: the pool for bricks of method m (split bricks and value bricks differ in size).
    BrickLoader(DeviceBrickPool* const pools[kMethodCount], unsigned threads);
    ~BrickLoader();
    BrickLoader(const BrickLoader&) = delete;
    BrickLoader& operator=(const BrickLoader&) = delete;

    // Queues the keys not yet resident or loading; loads that would evict a brick used by
    // `frame` (or later) are skipped. Returns how many were queued.
    int request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame);
    // Blocks until the queue is empty and no upload is in flight.
    void waitIdle();
    // Drops queued work and waits for the loads in flight (before the provider changes).
    void cancel();
    // The first error a worker met since the last call (rethrown by the renderer).
    std::exception_ptr takeError();

    std::uint64_t bytesUploaded() const { return mBytesUploaded; }
    std::uint64_t bricksUploaded() const { return mBricksUploaded; }
    std::uint64_t skippedNoRoom() const { return mNoRoom; }

private:
    struct Job {
        BrickKey key;
        std::uint64_t frame;
    };
    void work();
    void load(const Job& job, void* staging, cudaStream_t stream);

    DeviceBrickPool* mPools[kMethodCount];
    std::vector<std::thread> mThreads;
    std::mutex mMutex;
    std::condition_variable mWake, mIdle;
    std::deque<Job> mQueue;
    std::unordered_set<std::uint64_t> mQueued; // keys in mQueue
    BrickProvider* mProvider = nullptr;
    int mBusy = 0;
    bool mStop = false;
    std::exception_ptr mError;
    std::atomic<std::uint64_t> mBytesUploaded{0}, mBricksUploaded{0}, mNoRoom{0};
};

} // namespace svr::cuda
