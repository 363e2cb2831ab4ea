// Background brick loading for the CUDA backend, shared by every session of a renderer: worker
// threads take keys (newest request first, coarsest level first within it), get the decoded
// brick from its provider (LZO decoding happens there, on these CPU threads), copy it into
// their pinned staging buffer and upload it into a pool slot on their own stream. A brick is
// usable once its upload has completed. The queue is indexed by key, so a re-requested key
// moves to the front in O(1). A brick whose provider throws is remembered as broken (with the
// error) and never asked for again; frames draw its ancestor. Frames never wait unless they ask
// to (waitFor).
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "cuda/brick_pool.h"
#include "octree/brick_provider.h"
#include "render/renderer.h"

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

    // Queues the keys not yet resident, loading or broken, ahead of everything queued before;
    // loads that would evict a brick wanted by `frame` (or later) are skipped. The provider must
    // stay alive until cancel(provider) (or the loader's end) returns.
    int request(BrickProvider& provider, std::vector<BrickKey> keys, std::uint64_t frame);
    // Blocks until none of `keys` of `provider` is queued or being loaded (each is resident,
    // broken or skipped for want of room), or `cancel` says stop (then returns false).
    bool waitFor(const BrickProvider& provider, const std::vector<BrickKey>& keys,
                 const CancelToken* cancel);
    // Drops the queued loads of `provider`, waits for its loads in flight, and forgets which of
    // its bricks were broken (before the provider goes away).
    void cancel(const BrickProvider& provider);
    // True (and the error in *why) for a brick whose load failed.
    bool broken(const PoolKey& key, std::string* why = nullptr) const;
    // A CUDA error a worker met (the device is unusable), rethrown by the renderer.
    std::exception_ptr takeError();

    std::uint64_t bytesUploaded() const { return mBytesUploaded; }
    std::uint64_t bricksUploaded() const { return mBricksUploaded; }
    std::uint64_t skippedNoRoom() const { return mNoRoom; }

private:
    struct Job {
        BrickKey key;
        PoolKey poolKey;
        std::uint64_t frame;
        BrickProvider* provider;
    };
    struct Worker {
        std::unique_ptr<PinnedBuffer> staging;
        cudaStream_t stream = nullptr;
    };
    void work(Worker& worker);
    void load(const Job& job, Worker& worker);
    bool pending(const PoolKey& key) const; // queued or loading; the lock is held

    DeviceBrickPool* mPools[kMethodCount];
    int mDevice = 0;
    std::vector<Worker> mWorkers;
    std::vector<std::thread> mThreads;
    mutable std::mutex mMutex;
    std::condition_variable mWake, mProgress;
    std::list<Job> mQueue; // front first
    std::unordered_map<PoolKey, std::list<Job>::iterator, PoolKeyHash> mQueued;
    std::unordered_map<PoolKey, int, PoolKeyHash> mLoading; // in flight (count per key)
    std::unordered_map<std::uint64_t, int> mLoadingPerDataset;
    std::unordered_map<PoolKey, std::string, PoolKeyHash> mBroken;
    bool mStop = false;
    std::exception_ptr mError;
    std::atomic<std::uint64_t> mBytesUploaded{0}, mBricksUploaded{0}, mNoRoom{0};
};

} // namespace svr::cuda
