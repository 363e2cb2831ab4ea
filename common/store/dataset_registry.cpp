#include "store/dataset_registry.h"

#include <algorithm>
#include <filesystem>
#include <future>

#include <sys/stat.h>

#include "store/dataset_dir.h"
#include "store/store_format.h"

namespace svr {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxNameBytes = 255; // NAME_MAX of the filesystems a root lives on

// Which file a dataset's bricks.db is: a rebuild renames a new one in (another inode), so an
// open dataset whose file changed is stale. {0, 0} when there is none.
struct FileId {
    dev_t dev = 0;
    ino_t ino = 0;
    bool operator==(const FileId& o) const { return dev == o.dev && ino == o.ino; }
};

FileId fileIdOf(const std::string& dir) {
    struct stat st {};
    if (::stat((fs::path(dir) / store::kDatabaseFile).c_str(), &st) != 0) return {};
    return {st.st_dev, st.st_ino};
}

// `<name>.tmp-<pid>` and `<name>.old-<pid>`: a build's folders, not datasets of their own.
bool isSideFolder(const std::string& name) {
    for (const char* tag : {".tmp-", ".old-"}) {
        const std::size_t at = name.rfind(tag);
        if (at == std::string::npos || at == 0) continue;
        const std::string digits = name.substr(at + 5);
        if (!digits.empty() && digits.find_first_not_of("0123456789") == std::string::npos)
            return true;
    }
    return false;
}

// The name as it can be printed: control bytes (NUL included) as \xNN.
std::string printable(const std::string& name) {
    std::string out;
    for (unsigned char c : name.substr(0, 80)) {
        if (c < 0x20 || c == 0x7f) {
            const char* hex = "0123456789abcdef";
            out += std::string("\\x") + hex[c >> 4] + hex[c & 15];
        } else {
            out += char(c);
        }
    }
    return name.size() > 80 ? out + "..." : out;
}

// Why `name` is not one folder name, or "".
std::string badName(const std::string& name) {
    if (name.empty()) return "the dataset name is empty";
    if (name.size() > kMaxNameBytes)
        return "dataset name '" + printable(name) + "' is longer than 255 bytes";
    if (name.find('\0') != std::string::npos)
        return "dataset name '" + printable(name) + "' contains a NUL byte";
    if (name.front() == '/') return "dataset name '" + printable(name) + "' is an absolute path";
    if (name.find_first_of("/\\") != std::string::npos)
        return "dataset name '" + printable(name) + "' contains a path separator";
    if (name == "." || name == "..")
        return "dataset name '" + name + "' names a folder, not a dataset under the root";
    if (isSideFolder(name))
        return "dataset name '" + printable(name) + "' is a build's temporary folder";
    return "";
}

bool within(const fs::path& path, const fs::path& root) {
    auto p = path.begin();
    for (auto r = root.begin(); r != root.end(); ++r, ++p)
        if (p == path.end() || *p != *r) return false;
    return p != path.end(); // strictly below the root
}

} // namespace

Dataset::Dataset(std::string name_, std::shared_ptr<BrickStore> store_,
                 std::shared_ptr<Hooks> hooks)
    : name(std::move(name_)), store(std::move(store_)), mHooks(std::move(hooks)) {}

Dataset::~Dataset() {
    std::vector<Hook> hooks;
    {
        std::lock_guard<std::mutex> lock(mHooks->mutex);
        hooks = mHooks->hooks;
    }
    for (const Hook& hook : hooks) {
        try {
            hook(*store);
        } catch (...) {
            // A destructor cannot report it; the store closes regardless.
        }
    }
}

struct DatasetRegistry::Entry {
    std::shared_ptr<Dataset> open;                        // while the registry has it open
    std::weak_ptr<Dataset> alive;                         // while anyone holds it
    std::shared_future<std::shared_ptr<Dataset>> opening; // while its first open runs
    FileId file;                                          // the bricks.db it was opened from
};

DatasetRegistry::DatasetRegistry(std::string rootDir, RegistryOptions options)
    : mRootDir(std::move(rootDir)), mOptions(std::move(options)),
      mCache(std::make_shared<BrickCache>(mOptions.hostCacheBytes)),
      mHooks(std::make_shared<Dataset::Hooks>()) {
    std::error_code ec;
    if (!fs::is_directory(mRootDir, ec))
        throw StoreError(mRootDir + ": the datasets' root is not a folder");
    mCanonicalRoot = fs::canonical(mRootDir, ec).string();
    if (ec) throw StoreError(mRootDir + ": cannot resolve the datasets' root: " + ec.message());
    mOptions.base.cache = mCache;
}

DatasetRegistry::~DatasetRegistry() = default;

std::vector<std::string> DatasetRegistry::names() const {
    std::vector<std::string> out;
    std::error_code ec;
    for (fs::directory_iterator it(mCanonicalRoot, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        std::error_code fileEc;
        if (!badName(name).empty() || !fs::is_directory(it->path(), fileEc) ||
            !fs::is_regular_file(it->path() / store::kDatabaseFile, fileEc))
            continue;
        try {
            resolve(name); // a link that leads out of the root is not listed
        } catch (const StoreError&) {
            continue;
        }
        out.push_back(name);
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string DatasetRegistry::resolve(const std::string& name) const {
    const std::string bad = badName(name);
    if (!bad.empty()) throw StoreError(mRootDir + ": " + bad);
    const fs::path named = fs::path(mCanonicalRoot) / name;
    std::error_code ec;
    const fs::path real = fs::weakly_canonical(named, ec);
    if (ec) throw StoreError(mRootDir + ": cannot resolve dataset '" + name + "': " + ec.message());
    if (!within(real, mCanonicalRoot))
        throw StoreError(mRootDir + ": dataset '" + name + "' resolves to " + real.string() +
                         ", outside the root");
    if (!fs::exists(real, ec) && store::sideFolders(named, "old").empty())
        throw StoreError("no dataset '" + name + "' under " + mRootDir);
    return fs::exists(real, ec) ? real.string() : named.string(); // the store restores it
}

std::shared_ptr<Dataset> DatasetRegistry::open(const std::string& name) {
    const std::string dir = resolve(name);
    const FileId file = fileIdOf(dir);
    std::promise<std::shared_ptr<Dataset>> promise;
    Entry* entry = nullptr;
    std::shared_ptr<Dataset> stale; // released after the lock: its hooks may call back in
    {
        std::unique_lock<std::mutex> lock(mMutex);
        std::unique_ptr<Entry>& slot = mEntries[name];
        if (!slot) slot = std::make_unique<Entry>();
        entry = slot.get(); // entries are never erased, so the pointer stays valid
        // A dataset rebuilt (or replaced) since it was opened: the sessions on the old one keep
        // it until they let go, and from now on the name is the new one.
        const bool replaced = !entry->opening.valid() && !(entry->file == file);
        if (replaced) {
            stale = std::move(entry->open);
            entry->alive.reset();
        }
        if (entry->open) return entry->open;
        if (std::shared_ptr<Dataset> held = entry->alive.lock()) {
            entry->open = held; // closed but still held by a frame: the same object again
            return held;
        }
        if (entry->opening.valid()) {
            std::shared_future<std::shared_ptr<Dataset>> wait = entry->opening;
            lock.unlock();
            return wait.get(); // the first caller's dataset, or its StoreError
        }
        entry->opening = promise.get_future().share();
    }
    // Opened outside the lock: other datasets open meanwhile.
    std::shared_ptr<Dataset> dataset;
    try {
        dataset = std::make_shared<Dataset>(name, BrickStore::open(dir, mOptions.base), mHooks);
    } catch (...) {
        std::lock_guard<std::mutex> lock(mMutex);
        entry->opening = {};
        promise.set_exception(std::current_exception());
        throw;
    }
    std::lock_guard<std::mutex> lock(mMutex);
    entry->open = dataset;
    entry->alive = dataset;
    entry->file = file;
    entry->opening = {};
    promise.set_value(dataset);
    return dataset;
}

void DatasetRegistry::close(const std::string& name) {
    std::shared_ptr<Dataset> last; // released after the lock: its hooks may call back in
    std::lock_guard<std::mutex> lock(mMutex);
    auto it = mEntries.find(name);
    if (it != mEntries.end()) last = std::move(it->second->open);
}

void DatasetRegistry::onRelease(Dataset::Hook hook) {
    std::lock_guard<std::mutex> lock(mHooks->mutex);
    mHooks->hooks.push_back(std::move(hook));
}

std::vector<std::shared_ptr<BrickStore>> DatasetRegistry::openStores() const {
    std::vector<std::shared_ptr<BrickStore>> stores;
    std::lock_guard<std::mutex> lock(mMutex);
    for (const auto& [name, entry] : mEntries)
        if (std::shared_ptr<Dataset> d = entry->alive.lock()) stores.push_back(d->store);
    return stores;
}

} // namespace svr
