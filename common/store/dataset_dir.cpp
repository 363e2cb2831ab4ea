#include "store/dataset_dir.h"

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <thread>

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include "core/error.h"
#include "store/brick_store.h"

namespace svr::store {

fs::path datasetPath(const std::string& dir) {
    fs::path p = fs::path(dir).lexically_normal();
    if (p.has_filename()) return p;
    return p.parent_path(); // "a/b/" normalises to "a/b/" with an empty filename
}

fs::path temporaryPath(const fs::path& dir, long pid) {
    return fs::path(dir.string() + ".tmp-" + std::to_string(pid));
}

fs::path asidePath(const fs::path& dir, long pid) {
    return fs::path(dir.string() + ".old-" + std::to_string(pid));
}

bool processAlive(long pid) {
    if (pid <= 0 || pid > 0x7fffffffL) return false;
    return ::kill(pid_t(pid), 0) == 0 || errno == EPERM;
}

std::vector<SideFolder> sideFolders(const fs::path& dir, const std::string& tag) {
    std::vector<SideFolder> out;
    fs::path parent = dir.parent_path().empty() ? fs::path(".") : dir.parent_path();
    const std::string prefix = dir.filename().string() + "." + tag + "-";
    std::error_code ec;
    for (fs::directory_iterator it(parent, ec), end; !ec && it != end; it.increment(ec)) {
        std::string name = it->path().filename().string();
        if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
        std::string digits = name.substr(prefix.size());
        if (digits.size() > 10 || digits.find_first_not_of("0123456789") != std::string::npos)
            continue;
        out.push_back({dir.parent_path() / name, std::stol(digits)});
    }
    return out;
}

std::optional<fs::path> restoreAside(const fs::path& dir) {
    for (int attempt = 0; attempt < 200; ++attempt) {
        std::error_code ec;
        if (fs::exists(dir, ec)) return std::nullopt;
        auto aside = sideFolders(dir, "old");
        if (aside.empty()) return std::nullopt;
        bool waiting = false;
        for (const SideFolder& f : aside) {
            if (processAlive(f.pid) && attempt < 199) {
                waiting = true; // its writer is between the two renames; give it a moment
                continue;
            }
            if (std::rename(f.path.c_str(), dir.c_str()) == 0) {
                try {
                    fsyncPath(dir.parent_path().empty() ? fs::path(".") : dir.parent_path());
                } catch (const Error&) {
                }
                return dir;
            }
            if (fs::exists(dir, ec)) return std::nullopt; // someone else restored it
            return f.path; // cannot rename (read-only folder): read it where it lies
        }
        if (!waiting) return std::nullopt;
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return std::nullopt;
}

void cleanStaleFolders(const fs::path& dir) {
    restoreAside(dir);
    for (const char* tag : {"tmp", "old"})
        for (const SideFolder& f : sideFolders(dir, tag))
            if (!processAlive(f.pid)) removeTree(f.path);
}

void fsyncPath(const fs::path& path) {
    int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw fileError(path.string(), "cannot open to fsync: " + errnoText());
    int rc = ::fsync(fd);
    std::string why = rc != 0 ? errnoText() : std::string();
    ::close(fd);
    if (rc != 0) throw fileError(path.string(), "fsync failed: " + why);
}

void fsyncTree(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir))
        if (entry.is_regular_file()) fsyncPath(entry.path());
    fsyncPath(dir);
}

namespace {

fs::path parentOf(const fs::path& p) {
    return p.parent_path().empty() ? fs::path(".") : p.parent_path();
}

void renameOrThrow(const fs::path& from, const fs::path& to) {
    if (std::rename(from.c_str(), to.c_str()) != 0)
        throw fileError(to.string(), "cannot rename " + from.string() + " here: " + errnoText());
    fsyncPath(parentOf(to));
}

} // namespace

void installDataset(const fs::path& tmp, const fs::path& dir, bool twoRenames) {
    std::error_code ec;
    if (!fs::exists(dir, ec)) {
        renameOrThrow(tmp, dir);
        return;
    }
#ifdef RENAME_EXCHANGE
    if (!twoRenames) {
        if (::renameat2(AT_FDCWD, tmp.c_str(), AT_FDCWD, dir.c_str(), RENAME_EXCHANGE) == 0) {
            fsyncPath(parentOf(dir));
            removeTree(tmp); // now the previous dataset
            return;
        }
        if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP)
            throw fileError(dir.string(), "cannot exchange with " + tmp.string() + ": " + errnoText());
    }
#endif
    fs::path aside = asidePath(dir, long(::getpid()));
    removeTree(aside);
    renameOrThrow(dir, aside);
    try {
        renameOrThrow(tmp, dir);
    } catch (...) {
        std::rename(aside.c_str(), dir.c_str()); // put the previous dataset back
        throw;
    }
    removeTree(aside);
}

void removeTree(const fs::path& path) noexcept {
    std::error_code ec;
    fs::remove_all(path, ec);
}

} // namespace svr::store

namespace svr {

std::uint64_t datasetDiskBytes(const std::string& dir) {
    std::uint64_t total = 0;
    std::error_code ec;
    for (auto& entry : std::filesystem::recursive_directory_iterator(dir, ec))
        if (entry.is_regular_file(ec)) total += entry.file_size(ec);
    return total;
}

} // namespace svr
