#include "store/page_guard.h"

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <vector>

#include <db.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include "store/bdb_database.h"

namespace svr::store {

namespace {

// Berkeley DB 5.3's on-disk page layout (dbinc/db_page.h), host byte order. Not in db.h, so
// spelled out here; the meta page check below refuses any file these offsets would misread.
constexpr int kPgno = 8, kNextPgno = 16, kEntries = 20, kHighFree = 22, kLevel = 24, kType = 25;
constexpr int kOverhead = 32; // the 26-byte header, 2 unused bytes, the 4-byte checksum
constexpr int kMetaMagic = 12, kMetaPageSize = 20, kMetaEncrypt = 24, kMetaFlags = 26;
constexpr int kMetaLastPgno = 32, kMetaRoot = 88;
constexpr std::uint8_t kMetaChecksum = 0x01;                                // DBMETA_CHKSUM
constexpr std::uint8_t kInternalPage = 3, kLeafPage = 5, kOverflowPage = 7; // P_IBTREE, ...
constexpr std::uint8_t kKeyData = 1, kOverflowItem = 3;                     // B_KEYDATA, ...
constexpr int kLeafLevel = 1, kMaxLevels = 255;
constexpr std::uint32_t kRunPages = 32; // overflow pages read by one pread

std::uint16_t u16(const std::uint8_t* p) {
    std::uint16_t v;
    std::memcpy(&v, p, 2);
    return v;
}
std::uint32_t u32(const std::uint8_t* p) {
    std::uint32_t v;
    std::memcpy(&v, p, 4);
    return v;
}

// __bam_defcmp: bytes, then the shorter first.
int compareKey(const DbKey& key, const std::uint8_t* item, std::size_t size) {
    const int c = std::memcmp(key.data(), item, std::min(key.size(), size));
    if (c != 0) return c;
    return key.size() < size ? -1 : key.size() > size ? 1 : 0;
}

} // namespace

// One walk: page reads through a small buffer (overflow pages of one record lie one after
// another, so a run of them is one pread) and the first problem found.
struct PageGuard::Walk {
    const PageGuard& guard;
    std::vector<std::uint8_t>& buffer;
    std::uint64_t first = 0, count = 0; // the pages in `buffer`
    std::string error;

    bool fail(std::uint64_t pgno, const std::string& why) {
        error = "bricks.db page " + std::to_string(pgno) + " " + why + " (damaged database)";
        return false;
    }

    // Page `pgno`, reading `ahead` pages from it when it is not buffered; nullptr on error.
    const std::uint8_t* page(std::uint64_t pgno, std::uint64_t ahead = 1) {
        const std::uint32_t size = guard.mPageSize;
        if (pgno == 0 || pgno >= guard.mPageCount) {
            fail(pgno, "is referenced but outside the file");
            return nullptr;
        }
        if (pgno < first || pgno >= first + count) {
            ahead = std::clamp<std::uint64_t>(ahead, 1, guard.mPageCount - pgno);
            buffer.resize(std::size_t(ahead * size));
            std::size_t done = 0;
            while (done < buffer.size()) {
                ssize_t got = ::pread(guard.mFd, buffer.data() + done, buffer.size() - done,
                                      off_t(pgno * size + done));
                if (got < 0 && errno == EINTR) continue;
                if (got <= 0) {
                    count = 0;
                    fail(pgno, got < 0 ? std::string("cannot be read: ") + std::strerror(errno)
                                       : std::string("is past the end of the file"));
                    return nullptr;
                }
                done += std::size_t(got);
            }
            first = pgno;
            count = ahead;
        }
        const std::uint8_t* p = buffer.data() + std::size_t((pgno - first) * size);
        // Also refuses the pages Berkeley DB would take for holes (page number 0).
        if (u32(p + kPgno) != pgno) {
            fail(pgno, "holds page " + std::to_string(u32(p + kPgno)) + " (zeroed or misplaced)");
            return nullptr;
        }
        return p;
    }

    // The item offsets of a btree page: inside the page, above the index array.
    bool checkIndex(std::uint64_t pgno, const std::uint8_t* p, std::uint32_t entries) {
        const std::uint32_t highFree = u16(p + kHighFree);
        if (kOverhead + 2 * entries > highFree || highFree > guard.mPageSize)
            return fail(pgno, "has an impossible item index");
        for (std::uint32_t i = 0; i < entries; ++i) {
            const std::uint32_t at = u16(p + kOverhead + 2 * i);
            if (at < highFree || at + 4 > guard.mPageSize) // the smallest item is 4 bytes
                return fail(pgno, "has an item outside the page");
        }
        return true;
    }

    // A key-data item (BKEYDATA: length, type, bytes) inside the page; its bytes or nullptr.
    const std::uint8_t* keyData(std::uint64_t pgno, const std::uint8_t* p, std::uint32_t at,
                                std::size_t& size) {
        size = u16(p + at);
        if (p[at + 2] != kKeyData || at + 3 + size > guard.mPageSize) {
            fail(pgno, "has an item of an unexpected kind or size");
            return nullptr;
        }
        return p + at + 3;
    }

    std::uint32_t item(const std::uint8_t* p, std::uint32_t index) const {
        return u16(p + kOverhead + 2 * index);
    }

    // An internal page's child for `key`: bt_search.c's binary search over one index per item,
    // index 0 sorting below every key (bt_compare.c), else the item before the first greater.
    bool child(std::uint64_t pgno, const std::uint8_t* p, const DbKey& key, std::uint32_t& next) {
        const std::uint32_t entries = u16(p + kEntries);
        // __bam_search goes round again on an empty internal page, forever.
        if (entries == 0) return fail(pgno, "is an empty internal page");
        if (!checkIndex(pgno, p, entries)) return false;
        std::uint32_t base = 0, index = 0;
        int cmp = 1;
        for (std::uint32_t lim = entries; lim != 0; lim >>= 1) {
            index = base + (lim >> 1);
            if (index == 0) {
                cmp = 1;
            } else {
                const std::uint32_t at = item(p, index);
                const std::size_t size = u16(p + at);
                if (p[at + 2] != kKeyData || at + 12 + size > guard.mPageSize)
                    return fail(pgno, "has an internal item of an unexpected kind or size");
                cmp = compareKey(key, p + at + 12, size);
            }
            if (cmp == 0) break;
            if (cmp > 0) {
                base = index + 1;
                --lim;
            }
        }
        if (cmp != 0) index = base > 0 ? base - 1 : 0;
        const std::uint32_t at = item(p, index);
        if (p[at + 2] != kKeyData || at + 12 + u16(p + at) > guard.mPageSize)
            return fail(pgno, "has an internal item of an unexpected kind or size");
        next = u32(p + at + 4);
        return true;
    }

    // A leaf: bt_search.c's binary search over key/data pairs; on a match the data item and,
    // for an overflow record, its chain as db_overflow.c's __db_goff reads it.
    bool leaf(std::uint64_t pgno, const std::uint8_t* p, const DbKey& key) {
        const std::uint32_t entries = u16(p + kEntries);
        if (entries % 2 != 0) return fail(pgno, "is a leaf with an odd number of items");
        if (!checkIndex(pgno, p, entries)) return false;
        std::uint32_t base = 0, index = 0;
        int cmp = 1;
        for (std::uint32_t lim = entries / 2; lim != 0; lim >>= 1) {
            index = base + (lim >> 1) * 2;
            std::size_t size = 0;
            const std::uint8_t* bytes = keyData(pgno, p, item(p, index), size);
            if (!bytes) return false;
            cmp = compareKey(key, bytes, size);
            if (cmp == 0) break;
            if (cmp > 0) {
                base = index + 2;
                --lim;
            }
        }
        if (cmp != 0) return true; // not found: Berkeley DB reads nothing more
        // On-page duplicates share their key item; this database has none.
        if ((index >= 2 && item(p, index - 2) == item(p, index)) ||
            (index + 2 < entries && item(p, index + 2) == item(p, index)))
            return fail(pgno, "has duplicate keys");
        const std::uint32_t at = item(p, index + 1);
        if (p[at + 2] == kKeyData) {
            std::size_t size = 0;
            return keyData(pgno, p, at, size) != nullptr;
        }
        if (p[at + 2] != kOverflowItem || at + 12 > guard.mPageSize)
            return fail(pgno, "has a record of an unexpected kind");
        const std::uint32_t firstPage = u32(p + at + 4), length = u32(p + at + 8);
        return chain(firstPage, length);
    }

    // Every page of an overflow record is full but the last (__db_poff), so the chain's length
    // is known and a chain that is shorter, longer or loops is refused.
    bool chain(std::uint64_t pgno, std::uint32_t length) {
        const std::uint32_t space = guard.mPageSize - kOverhead;
        std::uint64_t needed = length;
        while (needed > 0) {
            if (pgno == 0) return fail(pgno, "ends an overflow record early");
            const std::uint8_t* p =
                page(pgno, std::min<std::uint64_t>(kRunPages, (needed + space - 1) / space));
            if (!p) return false;
            if (p[kType] != kOverflowPage) return fail(pgno, "is not the overflow page expected");
            const std::uint64_t here = std::min<std::uint64_t>(needed, space);
            if (u16(p + kHighFree) != here) return fail(pgno, "has a wrong overflow length");
            needed -= here;
            pgno = u32(p + kNextPgno);
        }
        return true;
    }

    bool search(const DbKey& key) {
        std::uint64_t pgno = guard.mRoot;
        int expected = -1;
        for (int depth = 0; depth <= kMaxLevels; ++depth) {
            const std::uint8_t* p = page(pgno);
            if (!p) return false;
            const int level = p[kLevel];
            if (expected >= 0 && level != expected)
                return fail(pgno, "is at btree level " + std::to_string(level) + ", not " +
                                      std::to_string(expected));
            if (level == kLeafLevel) {
                if (p[kType] != kLeafPage) return fail(pgno, "is not the leaf page expected");
                return leaf(pgno, p, key);
            }
            if (p[kType] != kInternalPage || level < 2)
                return fail(pgno, "is not the internal page expected");
            std::uint32_t next = 0;
            if (!child(pgno, p, key, next)) return false;
            expected = level - 1;
            pgno = next;
        }
        return fail(pgno, "is below 255 btree levels");
    }
};

PageGuard::PageGuard(const std::filesystem::path& file) {
    mFd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC);
    if (mFd < 0)
        throw BdbError(errno, "cannot open bricks.db: " + std::string(std::strerror(errno)));
    auto fail = [this](int code, const std::string& why) {
        ::close(mFd);
        mFd = -1;
        throw BdbError(code, why);
    };
    struct stat st {};
    if (::fstat(mFd, &st) != 0) fail(errno, "cannot stat bricks.db");
    mDevice = std::uint64_t(st.st_dev);
    mInode = std::uint64_t(st.st_ino);
    std::uint8_t meta[512];
    if (::pread(mFd, meta, sizeof meta, 0) != ssize_t(sizeof meta))
        fail(EINVAL, "bricks.db is shorter than a Berkeley DB meta page");
    if (u32(meta + kMetaMagic) != DB_BTREEMAGIC)
        fail(EINVAL, "bricks.db is not a Berkeley DB btree");
    mPageSize = u32(meta + kMetaPageSize);
    if (mPageSize < 512 || mPageSize > 65536 || (mPageSize & (mPageSize - 1)) != 0)
        fail(EINVAL, "bricks.db has an impossible page size");
    if (meta[kMetaEncrypt] != 0 || !(meta[kMetaFlags] & kMetaChecksum))
        fail(EINVAL, "bricks.db was not created with DB_CHKSUM (or is encrypted)");
    mPageCount = std::uint64_t(u32(meta + kMetaLastPgno)) + 1;
    if (std::uint64_t(st.st_size) != mPageCount * mPageSize)
        fail(EINVAL, "bricks.db is " + std::to_string(st.st_size) +
                         " bytes but its meta page says " + std::to_string(mPageCount * mPageSize) +
                         " (truncated or damaged copy)");
    mRoot = u32(meta + kMetaRoot);
    if (mRoot == 0 || mRoot >= mPageCount) fail(EINVAL, "bricks.db has an impossible root page");
}

PageGuard::~PageGuard() {
    if (mFd >= 0) ::close(mFd);
}

std::string PageGuard::check(const DbKey& key) const {
    thread_local std::vector<std::uint8_t> buffer;
    Walk walk{*this, buffer, 0, 0, {}};
    walk.search(key);
    return walk.error;
}

void PageGuard::scanAll() const {
    std::vector<std::uint8_t> chunk(std::size_t(mPageSize) *
                                    std::max<std::uint32_t>(1, (1u << 20) / mPageSize));
    for (std::uint64_t page = 0; page < mPageCount;) {
        const std::size_t want =
            std::size_t(std::min<std::uint64_t>(chunk.size() / mPageSize, mPageCount - page));
        const ssize_t got = ::pread(mFd, chunk.data(), want * mPageSize, off_t(page * mPageSize));
        if (got != ssize_t(want * mPageSize))
            throw BdbError(EIO, "cannot read bricks.db page " + std::to_string(page));
        for (std::size_t i = 0; i < want; ++i, ++page) {
            // Every page Berkeley DB writes carries its own number; the meta page's is 0.
            if (page != 0 && u32(chunk.data() + i * mPageSize + kPgno) != page)
                throw BdbError(EINVAL,
                               "bricks.db page " + std::to_string(page) +
                                   " is zeroed or misplaced (damaged or incompletely copied)");
        }
    }
}

} // namespace svr::store
