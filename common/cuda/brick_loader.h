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
#include <memory>
#include <unordered_map>
#include <vector>

#include "cuda/brick_pool.h"
#include "octree/brick_provider.h"

namespace svr::cuda {

class BrickLoader {
public:
    // pools[m]: the pool for bricks of method m (split bricks and value bricks differ in size).
    // Pinned staging buffers and streams are made here, on the caller's thread and `device`, so
    // a failure is the caller's exception, not a worker's.
    BrickLoader(DeviceBrickPool* const pools[kMethodCount], unsigned threads, int device);
    ~BrickLoader();
    BrickLoader(const BrickLoader&) = delete;
    BrickLoader& operator=(const BrickLoader&) = delete;

    // Queues the keys not yet resident or loading; loads that would evict a brick used by
    // `frame` (or later) are skipped. A key queued already takes the newer frame and moves to
    // the front. The provider must stay alive until cancel() (or the loader's end) returns.
    int request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame);
    // Blocks until the queue is empty and no upload is in flight.
    void waitIdle();
    // Drops queued work, waits for the loads in flight and forgets their errors (before the
    // provider changes or goes away).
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
        BrickProvider* provider;
    };
    struct Worker {
        std::unique_ptr<PinnedBuffer> staging;
        cudaStream_t stream = nullptr;
    };
    void work(Worker& worker);
    void load(const Job& job, Worker& worker);

    DeviceBrickPool* mPools[kMethodCount];
    int mDevice = 0;
    std::vector<Worker> mWorkers;
    std::vector<std::thread> mThreads;
    std::mutex mMutex;
    std::condition_variable mWake, mIdle;
    std::deque<Job> mQueue;
    std::unordered_map<std::uint64_t, std::uint64_t> mQueued; // key in mQueue -> newest frame
    int mBusy = 0;
    bool mStop = false;
    std::exception_ptr mError;
    std::atomic<std::uint64_t> mBytesUploaded{0}, mBricksUploaded{0}, mNoRoom{0};
};

} // namespace svr::cuda
