// Checks, before Berkeley DB reads a record, every page that read will touch for what Berkeley
// DB's page checksums do not cover, so that opening a dataset reads a few pages, not the file.
// docs/FORMAT.md ("Zero pages") says why each check exists.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "store/store_format.h"

namespace svr::store {

// Berkeley DB 5.3 takes a page whose LSN, page number and type are all zero for a hole in the
// file and skips its checksum; __bam_search loops forever on an empty internal page and
// __db_goff copies OV_LEN bytes without a bound. So the guard walks, on its own descriptor
// and with every offset bounds-checked, the path the btree search for a key takes (the same
// binary search and child rule as bt_search.c) and the record's overflow chain (as
// db_overflow.c), and refuses any page that is not where it says it is, of the kind expected
// there and consistent. Pages that pass are then read by Berkeley DB through their checksums.
class PageGuard {
public:
    // Opens `file`, reads its meta page and checks magic, page size, checksums on and the file
    // length against the last page number. Throws BdbError with the reason.
    explicit PageGuard(const std::filesystem::path& file);
    ~PageGuard();
    PageGuard(const PageGuard&) = delete;
    PageGuard& operator=(const PageGuard&) = delete;

    // "" when every page a get of `key` reads is sound (found or not), else the reason.
    // Thread-safe (pread only), bounded: at most one page per btree level and the record's
    // overflow pages.
    std::string check(const DbKey& key) const;

    // Reads every page once and refuses any that fails the checks a walk would make of it
    // (the pre-issue-9 open, kept as StoreOptions::scanPages). Throws BdbError.
    void scanAll() const;

    std::uint32_t pageSize() const { return mPageSize; }
    std::uint64_t pageCount() const { return mPageCount; }
    // Device and inode of the file read, to compare with the one Berkeley DB opens.
    std::uint64_t device() const { return mDevice; }
    std::uint64_t inode() const { return mInode; }

private:
    struct Walk;
    int mFd = -1;
    std::uint32_t mPageSize = 0;
    std::uint64_t mPageCount = 0;
    std::uint32_t mRoot = 0;
    std::uint64_t mDevice = 0, mInode = 0;
};

} // namespace svr::store
