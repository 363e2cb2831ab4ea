// One thread that runs posted jobs in order, with a bounded queue: the builder's row writer
// (brick rows cut, compressed and stored while the pipeline fits the next slices).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace svr {

// post() waits while `maxPending` jobs are queued (what queued jobs hold is memory the caller
// must count); after a job fails the rest are dropped and finish() or the next post() rethrows
// the failure. The destructor drops what is queued and joins.
class OrderedJobThread {
public:
    explicit OrderedJobThread(std::size_t maxPending) : mMaxPending(maxPending), mThread([this] { run(); }) {}
    ~OrderedJobThread() {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            mStop = true;
            mJobs.clear();
        }
        mWake.notify_all();
        mThread.join();
    }
    OrderedJobThread(const OrderedJobThread&) = delete;
    OrderedJobThread& operator=(const OrderedJobThread&) = delete;

    void post(std::function<void()> job) {
        std::unique_lock<std::mutex> lock(mMutex);
        mRoom.wait(lock, [this] { return mJobs.size() < mMaxPending || mError; });
        if (mError) std::rethrow_exception(mError);
        mJobs.push_back(std::move(job));
        mWake.notify_all();
    }

    void finish() {
        std::unique_lock<std::mutex> lock(mMutex);
        mRoom.wait(lock, [this] { return (mJobs.empty() && !mBusy) || mError; });
        if (mError) std::rethrow_exception(mError);
    }

private:
    void run() {
        std::unique_lock<std::mutex> lock(mMutex);
        for (;;) {
            mWake.wait(lock, [this] { return mStop || !mJobs.empty(); });
            if (mStop) return;
            std::function<void()> job = std::move(mJobs.front());
            mJobs.pop_front();
            mBusy = true;
            lock.unlock();
            std::exception_ptr error;
            try {
                job();
            } catch (...) {
                error = std::current_exception();
            }
            job = nullptr; // release the row's slices before waking the pipeline
            lock.lock();
            mBusy = false;
            if (error && !mError) {
                mError = error;
                mJobs.clear();
            }
            mRoom.notify_all();
        }
    }

    const std::size_t mMaxPending;
    std::mutex mMutex;
    std::condition_variable mWake, mRoom;
    std::deque<std::function<void()>> mJobs;
    bool mBusy = false, mStop = false;
    std::exception_ptr mError;
    std::thread mThread;
};

} // namespace svr
