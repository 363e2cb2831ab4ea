// A fixed pool of worker threads with one primitive: run a per-item functor over [0, count).
// Items are handed out dynamically in small chunks, so uneven items (rays that terminate early,
// bricks that are empty) balance across threads. The CPU render backend and the builder use it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace svr {

class ThreadPool {
public:
    // threads == 0: one per hardware thread.
    explicit ThreadPool(unsigned threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return unsigned(mWorkers.size()) + 1; } // the caller works too

    // Calls item(i) for every i in [0, count), on the pool and the calling thread, and returns
    // when all are done. The first exception thrown by an item is rethrown here. Not reentrant.
    void parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& item,
                     std::int64_t chunk = 0);

private:
    void workerLoop();
    void runChunks();

    std::vector<std::thread> mWorkers;
    std::mutex mMutex;
    std::condition_variable mWake;
    std::condition_variable mDone;
    const std::function<void(std::int64_t)>* mItem = nullptr;
    std::int64_t mCount = 0;
    std::int64_t mChunk = 1;
    std::int64_t mNext = 0;      // first item not yet claimed
    std::int64_t mRemaining = 0; // items claimed or not whose call has not returned
    std::uint64_t mGeneration = 0;
    bool mStop = false;
    std::exception_ptr mError;
};

} // namespace svr
