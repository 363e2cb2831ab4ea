// Berkeley DB reads under a watchdog. A damaged or truncated file can make a btree search spin,
// and a thread cannot be interrupted, so reads run on a few reader threads and the caller waits
// with a deadline. On a timeout the reader is marked failed (every later read is refused) and
// the stuck thread is abandoned with the handles it uses: they are never closed under it.
// A DB_RUNRECOVERY answer reopens the private environment and retries once.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "store/store_format.h"

namespace svr::store {

class ReadTimeout : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct ReadResult {
    enum class Status { Found, NotFound, Failed };
    Status status = Status::Failed;
    Bytes data;        // the record (Found)
    std::string error; // Berkeley DB's reason (Failed)
};

class DbReader {
public:
    struct Options {
        int threads = 4;
        int timeoutMs = 5000;
        std::uint64_t cacheBytes = 16u << 20;
        int maxReopens = 32;
        std::function<void(std::uint64_t)> beforeRead; // fault injection (tests)
    };
    // Opens the database (throws BdbError) and starts the reader threads.
    DbReader(const std::filesystem::path& dir, Options options);
    ~DbReader();
    DbReader(const DbReader&) = delete;
    DbReader& operator=(const DbReader&) = delete;

    // Throws ReadTimeout when the read does not finish in time or the reader has failed.
    ReadResult read(const DbKey& key);

    bool failed() const;
    std::uint64_t reopens() const;
    std::uint64_t timeouts() const;

private:
    struct Shared;
    std::shared_ptr<Shared> mShared;
    std::vector<std::thread> mThreads;
    int mTimeoutMs;
};

} // namespace svr::store
