// Berkeley DB reads under a watchdog. A damaged or truncated file can make a btree search spin,
// and a thread cannot be interrupted, so reads run on a few reader threads and the caller waits
// with a deadline that starts when a reader thread takes the read (a queue of slow reads is
// load, not damage). A read past its deadline fails alone: its thread is abandoned with the
// handles it uses (never closed under it) and a new thread takes its place; once 2 × threads
// threads were abandoned the reader fails and refuses every read. Before each read a
// PageGuard checks the pages it will touch. A DB_RUNRECOVERY answer reopens the private
// environment and retries once.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "store/store_format.h"

namespace svr::store {

// A read that did not finish within the timeout after a reader thread started it, or any read
// once the reader has failed.
class ReadTimeout : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// A read that waited Options::queueTimeoutMs for a reader thread and was never started: load,
// not a fault of the record.
class QueueTimeout : public ReadTimeout {
public:
    using ReadTimeout::ReadTimeout;
};

struct ReadResult {
    enum class Status { Found, NotFound, Failed };
    Status status = Status::Failed;
    Bytes data;        // the record (Found)
    std::string error; // Berkeley DB's or the page guard's reason (Failed)
};

class DbReader {
public:
    // Abandoned threads allowed per reader thread before the reader refuses every read.
    static constexpr int kAbandonedPerThread = 2;

    struct Options {
        int threads = 4;
        int timeoutMs = 5000;       // from the moment a reader thread starts the read
        int queueTimeoutMs = 60000; // longest wait for a reader thread to start it
        std::uint64_t cacheBytes = 16u << 20;
        int maxReopens = 32;
        bool scanPages = false; // read every page at open too (PageGuard::scanAll)
        std::function<void(std::uint64_t)> beforeRead; // fault injection (tests)
    };
    // Checks the file (PageGuard), opens the database (throws BdbError) and starts the threads.
    DbReader(const std::filesystem::path& dir, Options options);
    ~DbReader();
    DbReader(const DbReader&) = delete;
    DbReader& operator=(const DbReader&) = delete;

    // Throws QueueTimeout when no thread started the read in time, ReadTimeout when it did not
    // finish in time or the reader has failed.
    ReadResult read(const DbKey& key);

    // True once kAbandonedPerThread × threads reads were abandoned.
    bool failed() const;
    std::uint64_t reopens() const;
    std::uint64_t timeouts() const;      // reads abandoned (each abandoned its thread)
    std::uint64_t queueTimeouts() const; // reads refused after waiting for a thread

private:
    struct Shared;
    struct Job;
    void startThread();
    void abandon(const std::shared_ptr<Job>& job);

    std::shared_ptr<Shared> mShared;
    std::mutex mThreadsMutex;
    std::vector<std::thread> mThreads; // index = the thread's index in Shared
};

} // namespace svr::store
