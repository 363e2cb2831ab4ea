// The directory protocol of a dataset: temporary build folders, the atomic replacement of an
// existing dataset, fsync, and the recovery of a replacement interrupted by a crash.
// docs/FORMAT.md ("Atomic build") describes what each crash point leaves.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace svr::store {

namespace fs = std::filesystem;

// "a/b/" -> "a/b"; the path a dataset is named by.
fs::path datasetPath(const std::string& dir);

// `<dir>.tmp-<pid>` and `<dir>.old-<pid>`.
fs::path temporaryPath(const fs::path& dir, long pid);
fs::path asidePath(const fs::path& dir, long pid);

bool processAlive(long pid);

// Folders next to `dir` named `<dir>.<tag>-<pid>`, with the pid parsed.
struct SideFolder {
    fs::path path;
    long pid = 0;
};
std::vector<SideFolder> sideFolders(const fs::path& dir, const std::string& tag);

// An interrupted two-rename replacement leaves `dir` missing and the previous dataset at
// `<dir>.old-<pid>`: renames it back (or, if the folder is read-only, returns where it lies).
// Waits a moment while the owning process is alive (it is between its two renames).
std::optional<fs::path> restoreAside(const fs::path& dir);

// The builder's clean-up before a build: restoreAside, then removes `<dir>.tmp-*` and
// `<dir>.old-*` folders whose process is gone.
void cleanStaleFolders(const fs::path& dir);

// Puts the finished `tmp` at `dir`. No `dir`: one rename. An existing `dir`: an atomic
// exchange (renameat2 RENAME_EXCHANGE) then removal of the old one; where the filesystem has
// no exchange, or `twoRenames` is set (tests), dir -> <dir>.old-<pid>, tmp -> dir, remove old.
// The parent folder is fsynced after each rename. Throws svr::Error.
void installDataset(const fs::path& tmp, const fs::path& dir, bool twoRenames = false);

// fsync of a file or a folder; throws svr::Error.
void fsyncPath(const fs::path& path);
void fsyncTree(const fs::path& dir); // every regular file in `dir`, then `dir`

void removeTree(const fs::path& path) noexcept;

} // namespace svr::store
