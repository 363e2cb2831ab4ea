// A thread that runs posted jobs, with a bounded queue: the builder's row writer (brick rows
// cut, compressed and stored while the pipeline fits the next slices).
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

#include <pthread.h>

namespace svr {

// Jobs start in the order posted. When `maxPending` are queued, post() runs the oldest on the
// caller's thread instead of waiting for the thread (measured: the pipeline waited 0.3 s of a
// 2.1 s build for the row writer), so two may run at once: jobs must not depend on each other.
// What queued jobs hold is memory the caller must count. After a job on the thread fails the
// rest are dropped and finish() or the next post() rethrows the failure; one the caller runs
// throws from post(). The destructor drops what is queued and joins.
class JobThread {
public:
    // `name` (at most 15 characters) is what top -H and /proc/PID/task/*/comm show.
    JobThread(std::size_t maxPending, const char* name)
        : mMaxPending(maxPending), mThread([this, name] {
              pthread_setname_np(pthread_self(), name);
              run();
          }) {}
    ~JobThread() {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            mStop = true;
            mJobs.clear();
        }
        mWake.notify_all();
        mThread.join();
    }
    JobThread(const JobThread&) = delete;
    JobThread& operator=(const JobThread&) = delete;

    void post(std::function<void()> job) {
        std::unique_lock<std::mutex> lock(mMutex);
        while (mJobs.size() >= mMaxPending && !mError) {
            std::function<void()> oldest = std::move(mJobs.front());
            mJobs.pop_front();
            lock.unlock();
            oldest();
            oldest = nullptr; // what it held goes before the next one starts
            lock.lock();
        }
        if (mError) std::rethrow_exception(mError);
        mJobs.push_back(std::move(job));
        mWake.notify_all();
    }

    // Runs what is still queued on the caller's thread too, then waits for the thread's job.
    void finish() {
        std::unique_lock<std::mutex> lock(mMutex);
        while (!mJobs.empty() && !mError) {
            std::function<void()> oldest = std::move(mJobs.front());
            mJobs.pop_front();
            lock.unlock();
            oldest();
            oldest = nullptr;
            lock.lock();
        }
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
