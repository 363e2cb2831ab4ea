#include "store/bdb_database.h"

#include <cerrno>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include <db_cxx.h>

namespace svr::store {

namespace {

void onBdbError(const DbEnv* env, const char*, const char* message) {
    auto* self = static_cast<BdbDatabase*>(const_cast<DbEnv*>(env)->get_app_private());
    if (self) self->noteMessage(message);
}

constexpr std::uint32_t kMaxRecord = 1u << 30;

} // namespace

BdbDatabase::BdbDatabase(const std::filesystem::path& dir, Mode mode, std::uint64_t cacheBytes,
                         std::uint32_t pageSize) {
    auto fail = [this](int code, const std::string& what) {
        std::string message = what + ": " + describe(code);
        close();
        throw BdbError(code, message);
    };
    try {
        mEnv = new DbEnv(DB_CXX_NO_EXCEPTIONS);
        mEnv->set_app_private(this);
        mEnv->set_errcall(onBdbError);
        cacheBytes = std::max<std::uint64_t>(cacheBytes, 1u << 20);
        int rc = mEnv->set_cachesize(std::uint32_t(cacheBytes >> 30),
                                     std::uint32_t(cacheBytes & ((1u << 30) - 1)), 1);
        if (rc == 0) rc = mEnv->set_flags(DB_NOMMAP, 1); // read(2), never a mapping that can SIGBUS
        if (rc != 0) fail(rc, "cannot configure the Berkeley DB environment");
        rc = mEnv->open(dir.c_str(), DB_CREATE | DB_PRIVATE | DB_INIT_MPOOL | DB_THREAD, 0);
        if (rc != 0) fail(rc, "cannot open the Berkeley DB environment");
        mDb = new Db(mEnv, DB_CXX_NO_EXCEPTIONS);
        if (mode == Mode::Create) {
            rc = mDb->set_flags(DB_CHKSUM);
            if (rc == 0 && pageSize != 0) rc = mDb->set_pagesize(pageSize);
            if (rc != 0) fail(rc, "cannot configure bricks.db");
            rc = mDb->open(nullptr, kDatabaseFile, nullptr, DB_BTREE,
                           DB_CREATE | DB_EXCL | DB_THREAD, 0644);
        } else if (mode == Mode::Update) {
            rc = mDb->open(nullptr, kDatabaseFile, nullptr, DB_BTREE, DB_THREAD, 0);
        } else {
            rc = mDb->open(nullptr, kDatabaseFile, nullptr, DB_BTREE, DB_RDONLY | DB_THREAD, 0);
        }
        if (rc != 0) fail(rc, "cannot open bricks.db");
        if (mode == Mode::ReadOnly) {
            std::uint32_t flags = 0;
            mDb->get_flags(&flags);
            if (!(flags & DB_CHKSUM)) fail(EINVAL, "bricks.db was not created with DB_CHKSUM");
        }
    } catch (const DbException& e) {
        fail(e.get_errno(), e.what());
    } catch (const std::bad_alloc&) {
        fail(ENOMEM, "out of memory opening bricks.db");
    }
}

BdbDatabase::~BdbDatabase() { close(); }

int BdbDatabase::close() {
    int first = 0;
    try {
        if (mDb) {
            first = mDb->close(0);
            delete mDb;
            mDb = nullptr;
        }
        if (mEnv) {
            int rc = mEnv->close(0);
            if (first == 0) first = rc;
            delete mEnv;
            mEnv = nullptr;
        }
    } catch (const DbException& e) {
        if (first == 0) first = e.get_errno();
    }
    return first;
}

int BdbDatabase::trickle(int percent, int& written) {
    written = 0;
    if (!mEnv) return EINVAL;
    try {
        return mEnv->memp_trickle(percent, &written);
    } catch (const DbException& e) {
        return e.get_errno() != 0 ? e.get_errno() : EINVAL;
    }
}

int BdbDatabase::get(const DbKey& key, Bytes& buffer, std::size_t& size) {
    if (!mDb) return EINVAL;
    try {
        for (int attempt = 0; attempt < 3; ++attempt) {
            if (buffer.size() < 256) buffer.resize(256);
            Dbt k(const_cast<std::uint8_t*>(key.data()), std::uint32_t(key.size()));
            Dbt v;
            v.set_flags(DB_DBT_USERMEM);
            v.set_data(buffer.data());
            v.set_ulen(std::uint32_t(buffer.size()));
            int rc = mDb->get(nullptr, &k, &v, 0);
            if (rc == DB_BUFFER_SMALL) {
                if (v.get_size() > kMaxRecord) return EINVAL;
                buffer.resize(v.get_size());
                continue;
            }
            if (rc == 0) size = v.get_size();
            return rc;
        }
        return EINVAL;
    } catch (const DbException& e) {
        return e.get_errno() != 0 ? e.get_errno() : EINVAL;
    } catch (const std::bad_alloc&) {
        return ENOMEM;
    }
}

int BdbDatabase::put(const DbKey& key, const std::uint8_t* data, std::size_t size, bool replace) {
    if (!mDb) return EINVAL;
    try {
        Dbt k(const_cast<std::uint8_t*>(key.data()), std::uint32_t(key.size()));
        Dbt v(const_cast<std::uint8_t*>(data), std::uint32_t(size));
        return mDb->put(nullptr, &k, &v, replace ? 0 : DB_NOOVERWRITE);
    } catch (const DbException& e) {
        return e.get_errno() != 0 ? e.get_errno() : EINVAL;
    }
}

int BdbDatabase::cursorWalk(bool (*visit)(void*, const std::uint8_t*, std::size_t,
                                          const std::uint8_t*, std::size_t),
                            void* context, const DbKey* from) {
    if (!mDb) return EINVAL;
    Dbc* cursor = nullptr;
    int rc = mDb->cursor(nullptr, &cursor, 0);
    if (rc != 0) return rc;
    // DB_DBT_REALLOC: Berkeley DB grows the buffers as records need.
    Dbt k, v;
    k.set_flags(DB_DBT_REALLOC);
    v.set_flags(DB_DBT_REALLOC);
    std::uint32_t op = DB_NEXT;
    if (from) { // DB_SET_RANGE reads the start key from k, then fills it in
        k.set_data(std::malloc(from->size()));
        if (!k.get_data()) {
            cursor->close();
            return ENOMEM;
        }
        std::memcpy(k.get_data(), from->data(), from->size());
        k.set_size(std::uint32_t(from->size()));
        op = DB_SET_RANGE;
    }
    for (;; op = DB_NEXT) {
        rc = cursor->get(&k, &v, op);
        if (rc == DB_NOTFOUND) {
            rc = 0;
            break;
        }
        if (rc != 0) break;
        if (!visit(context, static_cast<const std::uint8_t*>(k.get_data()), k.get_size(),
                   static_cast<const std::uint8_t*>(v.get_data()), v.get_size()))
            break;
    }
    std::free(k.get_data());
    std::free(v.get_data());
    int closeRc = cursor->close();
    return rc != 0 ? rc : closeRc;
}

int BdbDatabase::verifyFile(const std::filesystem::path& dir, std::string& message) {
    BdbDatabase holder(dir, Mode::ReadOnly, 8u << 20);
    // Db::verify needs a handle that was never opened, in the same environment.
    holder.mDb->close(0);
    delete holder.mDb;
    holder.mDb = nullptr;
    int rc = 0;
    try {
        Db* verifier = new Db(holder.mEnv, DB_CXX_NO_EXCEPTIONS);
        rc = verifier->verify(kDatabaseFile, nullptr, nullptr, 0);
        delete verifier;
    } catch (const DbException& e) {
        rc = e.get_errno() != 0 ? e.get_errno() : EINVAL;
    }
    if (rc != 0) message = holder.describe(rc);
    return rc;
}

std::string BdbDatabase::errorText(int code) {
    std::string text = db_strerror(code);
    if (code == ENOSPC || code == EFBIG || code == EDQUOT)
        text += ": the disk is full or a file size limit was reached; free space and run it again";
    return text;
}

std::string BdbDatabase::describe(int code) const {
    std::string text = errorText(code);
    std::lock_guard<std::mutex> lock(mMessageMutex);
    if (!mLastMessage.empty()) text += " (" + mLastMessage + ")";
    return text;
}

void BdbDatabase::noteMessage(const char* message) {
    std::lock_guard<std::mutex> lock(mMessageMutex);
    mLastMessage = message ? message : "";
}

} // namespace svr::store
