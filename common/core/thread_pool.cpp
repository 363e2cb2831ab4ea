#include "core/thread_pool.h"

#include <algorithm>

namespace svr {

ThreadPool::ThreadPool(unsigned threads) {
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    for (unsigned i = 1; i < threads; ++i) mWorkers.emplace_back([this] { workerLoop(); });
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStop = true;
    }
    mWake.notify_all();
    for (auto& worker : mWorkers) worker.join();
}

void ThreadPool::parallelFor(std::int64_t count, const std::function<void(std::int64_t)>& item,
                             std::int64_t chunk) {
    if (count <= 0) return;
    if (chunk <= 0) chunk = std::max<std::int64_t>(1, count / (std::int64_t(size()) * 16));
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mItem = &item;
        mCount = count;
        mChunk = chunk;
        mNext = 0;
        mRemaining = count;
        mError = nullptr;
        ++mGeneration;
    }
    mWake.notify_all();
    runChunks();
    // Wait for the items, not for the workers: a worker that wakes after the caller took every
    // chunk has nothing to do, and waiting for it to be scheduled (behind the builder's reader
    // and row writer on two cores) was most of the callers' waiting.
    std::unique_lock<std::mutex> lock(mMutex);
    mDone.wait(lock, [this] { return mRemaining == 0; });
    mItem = nullptr;
    if (mError) std::rethrow_exception(mError);
}

void ThreadPool::runChunks() {
    std::unique_lock<std::mutex> lock(mMutex);
    for (;;) {
        if (mNext >= mCount) return;
        if (mError) { // the rest is abandoned: count it as done
            mRemaining -= mCount - mNext;
            mNext = mCount;
            if (mRemaining == 0) mDone.notify_all();
            return;
        }
        const std::int64_t begin = mNext, end = std::min(mCount, mNext + mChunk);
        mNext = end;
        const std::function<void(std::int64_t)>& item = *mItem;
        lock.unlock();
        std::exception_ptr error;
        try {
            for (std::int64_t i = begin; i < end; ++i) item(i);
        } catch (...) {
            error = std::current_exception();
        }
        lock.lock();
        if (error && !mError) mError = error;
        mRemaining -= end - begin;
        if (mRemaining == 0) mDone.notify_all();
    }
}

void ThreadPool::workerLoop() {
    std::uint64_t seen = 0;
    for (;;) {
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [&] { return mStop || mGeneration != seen; });
            if (mStop) return;
            seen = mGeneration;
        }
        runChunks();
    }
}

} // namespace svr
