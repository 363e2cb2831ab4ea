#include "store/db_reader.h"

#include <chrono>
#include <deque>
#include <future>
#include <mutex>
#include <shared_mutex>

#include <db.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "store/bdb_database.h"

namespace svr::store {

namespace {

struct Job {
    DbKey key;
    std::promise<ReadResult> promise;
    std::atomic<pid_t> worker{0}; // the thread reading it, to demote it if it gets stuck
};

// A thread abandoned inside Berkeley DB may spin forever; let it only have idle CPU.
void demote(pid_t tid) {
    if (tid <= 0) return;
    sched_param param{};
    ::sched_setscheduler(tid, SCHED_IDLE, &param);
    ::setpriority(PRIO_PROCESS, id_t(tid), 19);
}

struct FileId {
    dev_t dev = 0;
    ino_t ino = 0;
    bool operator==(const FileId& o) const { return dev == o.dev && ino == o.ino; }
};

FileId fileId(const std::filesystem::path& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) return {};
    return {st.st_dev, st.st_ino};
}

} // namespace

// Everything a reader thread touches. Owned jointly by the DbReader and its threads, so an
// abandoned thread keeps the handles alive (they leak with it) instead of using freed memory.
struct DbReader::Shared {
    std::filesystem::path dir;
    Options options;

    std::mutex queueMutex;
    std::condition_variable queueCv, exitCv;
    std::deque<std::shared_ptr<Job>> queue;
    bool stop = false;
    std::vector<bool> exited;

    std::shared_mutex dbMutex; // shared for reads, exclusive to reopen
    std::unique_ptr<BdbDatabase> db;
    std::uint64_t generation = 0;
    FileId file;
    std::string reopenError;

    std::atomic<bool> failed{false};
    std::atomic<std::uint64_t> reopens{0}, timeouts{0};

    std::unique_ptr<BdbDatabase> openDb() const {
        return std::make_unique<BdbDatabase>(dir, BdbDatabase::Mode::ReadOnly, options.cacheBytes);
    }

    void reopen(std::uint64_t seenGeneration) {
        std::unique_lock<std::shared_mutex> lock(dbMutex);
        if (generation != seenGeneration) return; // another thread reopened it already
        // Berkeley DB does not free a panicked private environment's page buffers on close, so
        // each reopen leaks what it had cached: bounded by maxReopens.
        db.reset();
        ++generation;
        if (reopens.load() >= std::uint64_t(std::max(0, options.maxReopens))) {
            reopenError = "Berkeley DB panicked " + std::to_string(reopens.load() + 1) +
                          " times; the dataset is too damaged to read on (open it again)";
            return;
        }
        // A dataset replaced under us must not be mixed with the index we loaded at open.
        if (!(fileId(dir / kDatabaseFile) == file)) {
            reopenError = "bricks.db was replaced since the dataset was opened; open it again";
            return;
        }
        try {
            db = openDb();
            reopens.fetch_add(1);
        } catch (const std::exception& e) {
            reopenError = std::string("cannot reopen after DB_RUNRECOVERY: ") + e.what();
        }
    }

    ReadResult perform(const DbKey& key, Bytes& buffer) {
        if (options.beforeRead) options.beforeRead(getBe64(key.data()));
        ReadResult result;
        for (int attempt = 0; attempt < 2; ++attempt) {
            std::uint64_t seen = 0;
            int rc = 0;
            std::size_t size = 0;
            std::string why;
            {
                std::shared_lock<std::shared_mutex> lock(dbMutex);
                seen = generation;
                if (!db) {
                    result.error = reopenError;
                    return result;
                }
                rc = db->get(key, buffer, size);
                if (rc != 0 && rc != DB_NOTFOUND) why = db->describe(rc);
            }
            if (rc == 0) {
                result.status = ReadResult::Status::Found;
                result.data.assign(buffer.begin(), buffer.begin() + std::ptrdiff_t(size));
                return result;
            }
            if (rc == DB_NOTFOUND) {
                result.status = ReadResult::Status::NotFound;
                return result;
            }
            result.error = why;
            if (rc != DB_RUNRECOVERY) return result;
            reopen(seen); // a panicked environment answers DB_RUNRECOVERY to everything
        }
        return result;
    }

    void work(std::size_t index) {
        Bytes buffer;
        for (;;) {
            std::shared_ptr<Job> job;
            {
                std::unique_lock<std::mutex> lock(queueMutex);
                queueCv.wait(lock, [&] { return stop || !queue.empty(); });
                if (queue.empty()) break;
                job = std::move(queue.front());
                queue.pop_front();
            }
            job->worker = pid_t(::syscall(SYS_gettid));
            ReadResult result;
            try {
                result = perform(job->key, buffer);
            } catch (const std::exception& e) {
                result.status = ReadResult::Status::Failed;
                result.error = e.what();
            }
            job->promise.set_value(std::move(result));
        }
        std::lock_guard<std::mutex> lock(queueMutex);
        exited[index] = true;
        exitCv.notify_all();
    }
};

DbReader::DbReader(const std::filesystem::path& dir, Options options)
    : mShared(std::make_shared<Shared>()), mTimeoutMs(std::max(1, options.timeoutMs)) {
    mShared->dir = dir;
    mShared->options = std::move(options);
    mShared->file = fileId(dir / kDatabaseFile);
    mShared->db = mShared->openDb();
    const int threads = std::max(1, mShared->options.threads);
    mShared->exited.assign(std::size_t(threads), false);
    for (int i = 0; i < threads; ++i) {
        std::shared_ptr<Shared> shared = mShared;
        mThreads.emplace_back([shared, i] { shared->work(std::size_t(i)); });
    }
}

DbReader::~DbReader() {
    {
        std::lock_guard<std::mutex> lock(mShared->queueMutex);
        mShared->stop = true;
    }
    mShared->queueCv.notify_all();
    // Threads still inside a read after a timeout's worth of waiting are stuck: detach them.
    std::unique_lock<std::mutex> lock(mShared->queueMutex);
    const auto wait = std::chrono::milliseconds(mShared->failed ? 50 : mTimeoutMs);
    mShared->exitCv.wait_for(lock, wait, [&] {
        for (bool e : mShared->exited)
            if (!e) return false;
        return true;
    });
    std::vector<bool> exited = mShared->exited;
    lock.unlock();
    for (std::size_t i = 0; i < mThreads.size(); ++i) {
        if (exited[i])
            mThreads[i].join();
        else
            mThreads[i].detach();
    }
}

ReadResult DbReader::read(const DbKey& key) {
    if (mShared->failed)
        throw ReadTimeout("an earlier read did not finish in time; the dataset is closed");
    auto job = std::make_shared<Job>();
    job->key = key;
    std::future<ReadResult> future = job->promise.get_future();
    {
        std::lock_guard<std::mutex> lock(mShared->queueMutex);
        mShared->queue.push_back(job);
    }
    mShared->queueCv.notify_one();
    if (future.wait_for(std::chrono::milliseconds(mTimeoutMs)) != std::future_status::ready) {
        mShared->failed = true;
        mShared->timeouts.fetch_add(1);
        demote(job->worker);
        throw ReadTimeout("the database read did not finish within " + std::to_string(mTimeoutMs) +
                          " ms (damaged file?); the dataset is closed");
    }
    return future.get();
}

bool DbReader::failed() const { return mShared->failed; }
std::uint64_t DbReader::reopens() const { return mShared->reopens; }
std::uint64_t DbReader::timeouts() const { return mShared->timeouts; }

} // namespace svr::store
