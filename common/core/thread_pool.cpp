#include "core/thread_pool.h"

#include <algorithm>

#include <pthread.h>

namespace svr {

ThreadPool::ThreadPool(unsigned threads) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 1; i < threads; ++i)
        mWorkers.emplace_back([this] {
            pthread_setname_np(pthread_self(), "svr-pool"); // for top -H and /proc/PID/task
            workerLoop();
        });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mWake.notify_all();
    for (auto& worker : mWorkers)
        worker.join();
}

void ThreadPool::unlist(Job& job) {
    auto it = std::find(mOpen.begin(), mOpen.end(), &job);
    if (it == mOpen.end()) return;
    if (mTurn == it) ++mTurn;
    mOpen.erase(it);
}

void ThreadPool::runChunk(Job& job, std::unique_lock<std::mutex>& lock) {
    if (job.error) { // the rest is abandoned: count it as done
        job.remaining -= job.count - job.next;
        job.next = job.count;
    } else {
        const std::int64_t begin = job.next, end = std::min(job.count, job.next + job.chunk);
        job.next = end;
        if (job.next >= job.count) unlist(job);
        const std::function<void(std::int64_t)>& item = *job.item;
        lock.unlock();
        std::exception_ptr error;
        try {
            for (std::int64_t i = begin; i < end; ++i)
                item(i);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        if (error && !job.error) job.error = error;
        job.remaining -= end - begin;
    }
    if (job.next >= job.count) unlist(job);
    if (job.remaining == 0) mDone.notify_all();
}

void ThreadPool::parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& item,
                             std::int64_t chunk) {
    if (count <= 0) return;
    if (chunk <= 0) chunk = std::max<std::int64_t>(1, count / (std::int64_t(size()) * 16));
    Job job;
    job.item = &item;
    job.count = count;
    job.chunk = chunk;
    job.remaining = count;
    std::unique_lock<std::mutex> lock(mMutex);
    mOpen.push_back(&job);
    if (!mWorkers.empty()) mWake.notify_all();
    // The caller works on its own items only, so a call never waits for another's.
    while (job.next < job.count)
        runChunk(job, lock);
    // Wait for the items, not for the workers: a worker that wakes after the caller took every
    // chunk has nothing to do, and waiting for it to be scheduled (behind the builder's reader
    // and row writer on two cores) was most of the callers' waiting.
    mDone.wait(lock, [&] { return job.remaining == 0; });
    if (job.error) std::rethrow_exception(job.error);
}

void ThreadPool::workerLoop() {
    std::unique_lock<std::mutex> lock(mMutex);
    for (;;) {
        mWake.wait(lock, [&] { return mStop || !mOpen.empty(); });
        if (mStop) return;
        // Round-robin over the calls in progress, a chunk each.
        if (mTurn == mOpen.end()) mTurn = mOpen.begin();
        Job& job = **mTurn;
        ++mTurn;
        runChunk(job, lock);
    }
}

} // namespace svr
