#include "store/db_reader.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <shared_mutex>

#include <db.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/syscall.h>
#include <unistd.h>

#include "store/bdb_database.h"
#include "store/page_guard.h"

namespace svr::store {

namespace {

using Clock = std::chrono::steady_clock;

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

// One read, handed from the caller to a reader thread. The caller's deadline runs from
// `started`, which the thread sets when it takes the job.
struct DbReader::Job {
    enum class State { Queued, Running, Done, Cancelled };
    DbKey key;
    std::mutex mutex;
    std::condition_variable cv;
    State state = State::Queued;
    Clock::time_point started;
    bool abandoned = false; // the caller gave up on it; its thread leaves once it returns
    std::size_t thread = 0; // index of the thread running it
    pid_t tid = 0;
    ReadResult result;
};

// Everything a reader thread touches. Owned jointly by the DbReader and its threads, so an
// abandoned thread keeps the handles alive (they leak with it) instead of using freed memory.
struct DbReader::Shared {
    std::filesystem::path dir;
    Options options;
    std::unique_ptr<PageGuard> guard;

    std::mutex queueMutex;
    std::condition_variable queueCv, exitCv;
    std::deque<std::shared_ptr<Job>> queue;
    bool stop = false;
    std::vector<bool> exited, abandoned; // per thread index

    // Shared for reads, exclusive to reopen. Timed, because a thread stuck inside Berkeley DB
    // holds its shared lock forever and a reopen must not wait for it.
    std::shared_timed_mutex dbMutex;
    std::unique_ptr<BdbDatabase> db;
    std::uint64_t generation = 0;
    FileId file;
    std::atomic<bool> unusable{false}; // no reopen possible: every read fails with reopenError
    std::mutex errorMutex;
    std::string reopenError;

    void giveUp(const std::string& why) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (reopenError.empty()) reopenError = why;
        unusable = true;
    }
    std::string whyUnusable() {
        std::lock_guard<std::mutex> lock(errorMutex);
        return reopenError;
    }

    std::atomic<bool> failed{false};
    std::atomic<std::uint64_t> reopens{0}, timeouts{0}, queueTimeouts{0};

    std::unique_ptr<BdbDatabase> openDb() const {
        return std::make_unique<BdbDatabase>(dir, BdbDatabase::Mode::ReadOnly, options.cacheBytes);
    }

    void reopen(std::uint64_t seenGeneration) {
        std::unique_lock<std::shared_timed_mutex> lock(dbMutex, std::defer_lock);
        if (!lock.try_lock_for(std::chrono::milliseconds(std::max(1, options.timeoutMs / 2)))) {
            giveUp("cannot reopen after DB_RUNRECOVERY: a read is stuck inside Berkeley DB "
                   "(open the dataset again)");
            return;
        }
        if (generation != seenGeneration) return; // another thread reopened it already
        // Berkeley DB does not free a panicked private environment's page buffers on close, so
        // each reopen leaks what it had cached: bounded by maxReopens.
        db.reset();
        ++generation;
        if (reopens.load() >= std::uint64_t(std::max(0, options.maxReopens))) {
            giveUp("Berkeley DB panicked " + std::to_string(reopens.load() + 1) +
                   " times; the dataset is too damaged to read on (open it again)");
            return;
        }
        // A dataset replaced under us must not be mixed with the index we loaded at open.
        if (!(fileId(dir / kDatabaseFile) == file)) {
            giveUp("bricks.db was replaced since the dataset was opened; open it again");
            return;
        }
        try {
            db = openDb();
            reopens.fetch_add(1);
        } catch (const std::exception& e) {
            giveUp(std::string("cannot reopen after DB_RUNRECOVERY: ") + e.what());
        }
    }

    ReadResult perform(const DbKey& key, Bytes& buffer) {
        if (options.beforeRead) options.beforeRead(getBe64(key.data()));
        ReadResult result;
        // Pages Berkeley DB would read without a checksum, or walk without a bound.
        result.error = guard->check(key);
        if (!result.error.empty()) return result;
        for (int attempt = 0; attempt < 2; ++attempt) {
            std::uint64_t seen = 0;
            int rc = 0;
            std::size_t size = 0;
            std::string why;
            {
                std::shared_lock<std::shared_timed_mutex> lock(dbMutex);
                seen = generation;
                if (!db || unusable) {
                    result.error = whyUnusable();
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

    // Takes the next job that is still wanted and marks it started; nullptr to exit.
    std::shared_ptr<Job> next(std::size_t index) {
        std::unique_lock<std::mutex> lock(queueMutex);
        for (;;) {
            queueCv.wait(lock, [&] { return stop || !queue.empty(); });
            if (queue.empty()) return nullptr;
            std::shared_ptr<Job> job = std::move(queue.front());
            queue.pop_front();
            {
                std::lock_guard<std::mutex> jobLock(job->mutex);
                if (job->state == Job::State::Cancelled) continue;
                job->state = Job::State::Running;
                job->started = Clock::now();
                job->thread = index;
                job->tid = pid_t(::syscall(SYS_gettid));
            }
            job->cv.notify_all(); // the caller's deadline starts now
            return job;
        }
    }

    void work(std::size_t index) {
        Bytes buffer;
        while (std::shared_ptr<Job> job = next(index)) {
            ReadResult result;
            try {
                result = perform(job->key, buffer);
            } catch (const std::exception& e) {
                result.status = ReadResult::Status::Failed;
                result.error = e.what();
            }
            bool replaced = false;
            {
                std::lock_guard<std::mutex> lock(job->mutex);
                job->result = std::move(result);
                job->state = Job::State::Done;
                replaced = job->abandoned;
            }
            job->cv.notify_all();
            if (replaced) break; // a new thread took this one's place
        }
        std::lock_guard<std::mutex> lock(queueMutex);
        exited[index] = true;
        exitCv.notify_all();
    }
};

DbReader::DbReader(const std::filesystem::path& dir, Options options)
    : mShared(std::make_shared<Shared>()) {
    Shared& s = *mShared;
    s.dir = dir;
    s.options = std::move(options);
    s.options.threads = std::max(1, s.options.threads);
    s.options.timeoutMs = std::max(1, s.options.timeoutMs);
    s.options.queueTimeoutMs = std::max(1, s.options.queueTimeoutMs);
    s.guard = std::make_unique<PageGuard>(dir / kDatabaseFile);
    if (s.options.scanPages) s.guard->scanAll();
    s.file = fileId(dir / kDatabaseFile);
    if (!(s.file == FileId{dev_t(s.guard->device()), ino_t(s.guard->inode())}))
        throw BdbError(EAGAIN, "bricks.db was replaced while it was being opened");
    s.db = s.openDb();
    for (int i = 0; i < s.options.threads; ++i)
        startThread();
}

void DbReader::startThread() {
    std::lock_guard<std::mutex> threadsLock(mThreadsMutex);
    std::size_t index = 0;
    {
        std::lock_guard<std::mutex> lock(mShared->queueMutex);
        index = mShared->exited.size();
        mShared->exited.push_back(false);
        mShared->abandoned.push_back(false);
    }
    std::shared_ptr<Shared> shared = mShared;
    mThreads.emplace_back([shared, index] { shared->work(index); });
}

DbReader::~DbReader() {
    {
        std::lock_guard<std::mutex> lock(mShared->queueMutex);
        mShared->stop = true;
    }
    mShared->queueCv.notify_all();
    // A thread still inside a read a timeout's worth after the last caller left is stuck too.
    std::unique_lock<std::mutex> lock(mShared->queueMutex);
    mShared->exitCv.wait_for(lock, std::chrono::milliseconds(mShared->options.timeoutMs), [&] {
        for (std::size_t i = 0; i < mShared->exited.size(); ++i)
            if (!mShared->exited[i] && !mShared->abandoned[i]) return false;
        return true;
    });
    std::vector<bool> exited = mShared->exited;
    lock.unlock();
    std::lock_guard<std::mutex> threadsLock(mThreadsMutex);
    for (std::size_t i = 0; i < mThreads.size(); ++i) {
        if (exited[i])
            mThreads[i].join();
        else
            mThreads[i].detach();
    }
}

void DbReader::abandon(const std::shared_ptr<Job>& job) {
    Shared& s = *mShared;
    s.timeouts.fetch_add(1);
    bool replace = false;
    {
        std::lock_guard<std::mutex> lock(s.queueMutex);
        s.abandoned[job->thread] = true;
        std::size_t count = 0;
        for (bool a : s.abandoned)
            count += a;
        if (count >= std::size_t(kAbandonedPerThread * s.options.threads))
            s.failed = true;
        else
            replace = !s.stop;
    }
    demote(job->tid);
    if (replace) startThread();
}

ReadResult DbReader::read(const DbKey& key) {
    Shared& s = *mShared;
    if (s.failed) throw ReadTimeout("too many reads did not finish in time; the dataset is closed");
    auto job = std::make_shared<Job>();
    job->key = key;
    const Clock::time_point queued = Clock::now();
    {
        std::lock_guard<std::mutex> lock(s.queueMutex);
        s.queue.push_back(job);
    }
    s.queueCv.notify_one();
    std::unique_lock<std::mutex> lock(job->mutex);
    const auto queueLimit = queued + std::chrono::milliseconds(s.options.queueTimeoutMs);
    if (!job->cv.wait_until(lock, queueLimit, [&] { return job->state != Job::State::Queued; })) {
        job->state = Job::State::Cancelled; // the thread that pops it skips it
        s.queueTimeouts.fetch_add(1);
        throw QueueTimeout("no reader thread took the read within " +
                           std::to_string(s.options.queueTimeoutMs) + " ms (overloaded)");
    }
    const auto limit = job->started + std::chrono::milliseconds(s.options.timeoutMs);
    if (!job->cv.wait_until(lock, limit, [&] { return job->state == Job::State::Done; })) {
        job->abandoned = true;
        lock.unlock();
        abandon(job);
        throw ReadTimeout("the database read did not finish within " +
                          std::to_string(s.options.timeoutMs) + " ms (damaged file?)");
    }
    return std::move(job->result);
}

bool DbReader::failed() const {
    return mShared->failed;
}
std::uint64_t DbReader::reopens() const {
    return mShared->reopens;
}
std::uint64_t DbReader::timeouts() const {
    return mShared->timeouts;
}
std::uint64_t DbReader::queueTimeouts() const {
    return mShared->queueTimeouts;
}

} // namespace svr::store
