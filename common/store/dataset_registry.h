// Every dataset under one root folder, served by name: each opened once and shared by whoever
// renders it, all under one host-cache budget. Names are confined to the root, so a name from
// a client can never reach another folder.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "store/brick_cache.h"
#include "store/brick_store.h"

namespace svr {

struct RegistryOptions {
    std::uint64_t hostCacheBytes = 2ull << 30; // decoded bricks of all datasets together
    StoreOptions base; // options of every store; its cache is replaced by the registry's
};

// One open dataset. The registry holds it while it is open; a frame holds it while it reads
// it. When the last holder lets go, the release hooks run (the store still alive), then the
// store closes.
class Dataset {
public:
    using Hook = std::function<void(const BrickProvider&)>;
    struct Hooks {
        std::mutex mutex;
        std::vector<Hook> hooks;
    };
    Dataset(std::string name, std::shared_ptr<BrickStore> store, std::shared_ptr<Hooks> hooks);
    ~Dataset();
    Dataset(const Dataset&) = delete;
    Dataset& operator=(const Dataset&) = delete;

    const std::string name;
    const std::shared_ptr<BrickStore> store;

private:
    std::shared_ptr<Hooks> mHooks;
};

class DatasetRegistry {
public:
    // Throws StoreError when rootDir is not a folder.
    DatasetRegistry(std::string rootDir, RegistryOptions options = {});
    ~DatasetRegistry();
    DatasetRegistry(const DatasetRegistry&) = delete;
    DatasetRegistry& operator=(const DatasetRegistry&) = delete;

    // Folders directly under the root that hold a bricks.db (a build's temporary and set-aside
    // folders excluded), sorted.
    std::vector<std::string> names() const;

    // The dataset `name`, opened on first use; while it is open (or still held after close)
    // every call returns the same object, and concurrent first calls open it once. Throws
    // StoreError for a name that is not one folder under the root (empty, absolute, '/' or
    // '\', '.' or '..', NUL, over 255 bytes, resolving outside the root through a link), for
    // an unknown name ("no dataset 'x' under ROOT") and for a dataset that does not open.
    std::shared_ptr<Dataset> open(const std::string& name);

    // Drops the registry's reference; holders keep the dataset until they let go. Unknown or
    // closed names are ignored.
    void close(const std::string& name);

    // Called with the store of every dataset when it is finally released, before the store is
    // destroyed (the renderer forgets its bricks there). On the releasing thread; exceptions
    // are swallowed.
    void onRelease(Dataset::Hook hook);

    // The stores of the datasets alive now (open, or still held after close), for statistics.
    std::vector<std::shared_ptr<BrickStore>> openStores() const;

    const std::string& rootDir() const { return mRootDir; }
    const std::shared_ptr<BrickCache>& cache() const { return mCache; }

private:
    struct Entry;
    std::string resolve(const std::string& name) const; // the dataset's folder, or throws

    const std::string mRootDir;
    std::string mCanonicalRoot;
    RegistryOptions mOptions;
    std::shared_ptr<BrickCache> mCache;
    std::shared_ptr<Dataset::Hooks> mHooks;
    mutable std::mutex mMutex;
    std::map<std::string, std::unique_ptr<Entry>> mEntries;
};

} // namespace svr
