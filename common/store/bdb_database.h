// One dataset's bricks.db opened in its own private Berkeley DB environment (DB_PRIVATE |
// DB_INIT_MPOOL | DB_THREAD: no region files, no locking, so any number of processes can read
// a dataset without write access to it). Error codes are returned, never thrown.
#pragma once

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "store/store_format.h"

class Db;
class DbEnv;

namespace svr::store {

// Opening failed: `code` is the Berkeley DB or errno code, what() the reason.
class BdbError : public std::runtime_error {
public:
    BdbError(int code, const std::string& what) : std::runtime_error(what), mCode(code) {}
    int code() const { return mCode; }

private:
    int mCode;
};

class BdbDatabase {
public:
    enum class Mode { Create, ReadOnly, Update }; // Update: an existing file, read-write (tests)
    BdbDatabase(const std::filesystem::path& dir, Mode mode, std::uint64_t cacheBytes,
                std::uint32_t pageSize = 0);
    ~BdbDatabase();
    BdbDatabase(const BdbDatabase&) = delete;
    BdbDatabase& operator=(const BdbDatabase&) = delete;

    // 0, DB_NOTFOUND, DB_RUNRECOVERY or another code. `buffer` grows to fit; `size` is the
    // record's length. Safe to call from several threads at once (read-only mode).
    int get(const DbKey& key, Bytes& buffer, std::size_t& size);
    // DB_KEYEXIST when `key` is already there (unless `replace`).
    int put(const DbKey& key, const std::uint8_t* data, std::size_t size, bool replace = false);
    // Flushes and closes; returns the first error. The destructor closes too.
    int close();

    // Writes dirty cache pages out (computing their checksums) until `percent` of the cache is
    // clean, so that a thread doing this beside a writer leaves the writer's puts the copying
    // only. Returns a DB code; `written` is the pages it wrote. Safe beside put().
    int trickle(int percent, int& written);

    // Walks every record in key order (from the first key >= `from` when given); `visit`
    // returns false to stop. Returns a DB code. Several walks may run at once in read-only mode.
    template <typename Visit>
    int forEach(Visit&& visit, const DbKey* from = nullptr);

    // The code's text and the last message Berkeley DB reported, for error messages.
    std::string describe(int code) const;
    // db_strerror(code), with what to do when the disk is full or a file size limit was hit.
    static std::string errorText(int code);

    // Db::verify over the closed file (structure, page checksums, key order).
    static int verifyFile(const std::filesystem::path& dir, std::string& message);

    // Used by forEach (implemented in the .cpp to keep db_cxx.h out of this header).
    int cursorWalk(bool (*visit)(void*, const std::uint8_t*, std::size_t, const std::uint8_t*,
                                 std::size_t),
                   void* context, const DbKey* from);

    void noteMessage(const char* message);

private:
    DbEnv* mEnv = nullptr;
    Db* mDb = nullptr;
    mutable std::mutex mMessageMutex;
    std::string mLastMessage;
};

template <typename Visit>
int BdbDatabase::forEach(Visit&& visit, const DbKey* from) {
    return cursorWalk(
        [](void* c, const std::uint8_t* k, std::size_t ks, const std::uint8_t* v, std::size_t vs) {
            return (*static_cast<std::remove_reference_t<Visit>*>(c))(k, ks, v, vs);
        },
        &visit, from);
}

} // namespace svr::store
