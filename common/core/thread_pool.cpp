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
        mError = nullptr;
        ++mGeneration;
        mBusy = unsigned(mWorkers.size());
    }
    mWake.notify_all();
    runChunks();
    std::unique_lock<std::mutex> lock(mMutex);
    mDone.wait(lock, [this] { return mBusy == 0; });
    mItem = nullptr;
    if (mError) std::rethrow_exception(mError);
}

void ThreadPool::runChunks() {
    for (;;) {
        std::int64_t begin;
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (mNext >= mCount || mError) return;
            begin = mNext;
            mNext = std::min(mCount, mNext + mChunk);
        }
        std::int64_t end = std::min(mCount, begin + mChunk);
        try {
            for (std::int64_t i = begin; i < end; ++i) (*mItem)(i);
        } catch (...) {
            std::lock_guard<std::mutex> lock(mMutex);
            if (!mError) mError = std::current_exception();
            return;
        }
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
        {
            std::lock_guard<std::mutex> lock(mMutex);
            if (--mBusy == 0) mDone.notify_all();
        }
    }
}

} // namespace svr
