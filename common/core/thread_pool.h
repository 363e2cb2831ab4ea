// A fixed pool of worker threads with one primitive: run a per-item functor over [0, count).
// Items are handed out dynamically in small chunks, so uneven items (rays that terminate early,
// bricks that are empty) balance across threads. Many callers may run parallelFor at once (the
// render sessions of a server): each caller works on its own items, and the workers share
// themselves round-robin, a chunk at a time, among every call in progress, so concurrent calls
// get fair shares of the pool. The CPU render backend and the builder use it.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <list>
#include <mutex>
#include <thread>
#include <vector>

namespace svr {

class ThreadPool {
public:
    // threads == 0: one per hardware thread (the callers' threads count as one of them).
    explicit ThreadPool(unsigned threads = 0);
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    unsigned size() const { return unsigned(mWorkers.size()) + 1; } // the caller works too

    // Calls item(i) for every i in [0, count), on the pool and the calling thread, and returns
    // when all are done. The first exception thrown by an item is rethrown here and the items
    // not yet started are skipped. Thread-safe, and reentrant (an item may call it again).
    void parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& item,
                     std::int64_t chunk = 0);

private:
    struct Job {
        const std::function<void(std::int64_t)>* item = nullptr;
        std::int64_t count = 0, chunk = 1;
        std::int64_t next = 0;      // first item not yet claimed
        std::int64_t remaining = 0; // items whose call has not returned (or been skipped)
        std::exception_ptr error;
    };
    // Claims and runs one chunk of `job`; the lock is held on entry and on return.
    void runChunk(Job& job, std::unique_lock<std::mutex>& lock);
    void unlist(Job& job);
    void workerLoop();

    std::vector<std::thread> mWorkers;
    std::mutex mMutex;
    std::condition_variable mWake; // a job with unclaimed items was listed
    std::condition_variable mDone; // some job's remaining reached zero
    std::list<Job*> mOpen;         // jobs with unclaimed items, in the order they came
    std::list<Job*>::iterator mTurn = mOpen.end(); // the job the next worker chunk goes to
    bool mStop = false;
};

} // namespace svr
