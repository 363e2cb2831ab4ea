#include "readers/file_io.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cstdlib>
#include <vector>

#include "core/error.h"

namespace svr {
namespace {

class Fd {
public:
    explicit Fd(const std::string& path) : mFd(::open(path.c_str(), O_RDONLY | O_CLOEXEC)) {
        if (mFd < 0) throw fileError(path, "cannot open: " + errnoText());
    }
    ~Fd() {
        if (mFd >= 0) ::close(mFd);
    }
    Fd(const Fd&) = delete;
    Fd& operator=(const Fd&) = delete;
    int get() const { return mFd; }
    int release() {
        int fd = mFd;
        mFd = -1;
        return fd;
    }

private:
    int mFd;
};

// "a/./b/../c" -> "a/c"; returns false when ".." climbs above the start.
bool normaliseRelative(const std::string& path, std::string& out) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (start <= path.size()) {
        std::size_t slash = path.find('/', start);
        if (slash == std::string::npos) slash = path.size();
        std::string part = path.substr(start, slash - start);
        start = slash + 1;
        if (part.empty() || part == ".") continue;
        if (part == "..") {
            if (parts.empty()) return false;
            parts.pop_back();
        } else {
            parts.push_back(part);
        }
    }
    out.clear();
    for (const auto& p : parts)
        out += (out.empty() ? "" : "/") + p;
    return true;
}

std::string realPath(const std::string& path) {
    char* resolved = ::realpath(path.c_str(), nullptr);
    if (!resolved) return "";
    std::string out = resolved;
    std::free(resolved);
    return out;
}

bool isInside(const std::string& path, const std::string& folder) {
    if (folder == "/") return path.size() > 1 && path[0] == '/';
    return path.size() > folder.size() + 1 && path.compare(0, folder.size(), folder) == 0 &&
           path[folder.size()] == '/';
}

} // namespace

std::uint64_t regularFileSize(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw fileError(path, "cannot open: " + errnoText());
    if (S_ISDIR(st.st_mode)) throw fileError(path, "is a directory, not a volume file");
    if (!S_ISREG(st.st_mode)) throw fileError(path, "is not a regular file");
    return std::uint64_t(st.st_size);
}

bool fileExists(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

std::string readFileBytes(const std::string& path, std::uint64_t offset, std::size_t maxBytes) {
    Fd fd(path);
    std::string out(maxBytes, '\0');
    std::size_t done = 0;
    while (done < maxBytes) {
        ssize_t n = ::pread(fd.get(), &out[done], maxBytes - done, off_t(offset + done));
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw fileError(path, "cannot read: " + errnoText());
        if (n == 0) break;
        done += std::size_t(n);
    }
    out.resize(done);
    return out;
}

bool hasGzipMagic(const std::string& path, std::uint64_t offset) {
    std::string magic = readFileBytes(path, offset, 2);
    return magic.size() == 2 && static_cast<unsigned char>(magic[0]) == 0x1f &&
           static_cast<unsigned char>(magic[1]) == 0x8b;
}

std::string readGzipPrefix(const std::string& path, std::uint64_t offset, std::size_t maxBytes) {
    Fd fd(path);
    if (::lseek(fd.get(), off_t(offset), SEEK_SET) < 0)
        throw fileError(path, "cannot seek: " + errnoText());
    gzFile gz = gzdopen(fd.get(), "rb");
    if (!gz) throw fileError(path, "cannot start reading the gzip stream");
    fd.release();
    std::string out(maxBytes, '\0');
    int n = maxBytes ? gzread(gz, &out[0], unsigned(std::min<std::size_t>(maxBytes, INT_MAX))) : 0;
    int code = Z_OK;
    std::string message = n < 0 ? gzerror(gz, &code) : "";
    gzclose(gz);
    if (n < 0) throw fileError(path, "gzip data is corrupt (" + message + ")");
    out.resize(std::size_t(n));
    return out;
}

std::string parentFolder(const std::string& path) {
    auto slash = path.find_last_of('/');
    if (slash == std::string::npos) return ".";
    if (slash == 0) return "/";
    return path.substr(0, slash);
}

std::string confinedDataPath(const std::string& headerPath, const std::string& name) {
    if (name.empty()) throw fileError(headerPath, "'data file' is empty");
    const std::string folder = parentFolder(headerPath);
    const std::string realFolder = realPath(folder);
    if (realFolder.empty())
        throw fileError(headerPath, "cannot resolve the header's folder: " + errnoText());
    // Lexically first, so "../x" is refused even when it does not exist; then through realpath,
    // which also catches absolute names and symbolic links that leave the folder.
    std::string candidate = name;
    if (name[0] != '/') {
        std::string normal;
        if (!normaliseRelative(name, normal) || normal.empty())
            throw fileError(headerPath,
                            "data file '" + name + "' is outside the header's folder (refused)");
        candidate = folder + "/" + normal;
    }
    const std::string resolved = realPath(candidate);
    if (resolved.empty()) {
        if (name[0] == '/' && !isInside(name, realFolder))
            throw fileError(headerPath,
                            "data file '" + name + "' is outside the header's folder (refused)");
        throw fileError(headerPath, "data file '" + name + "' not found: " + errnoText());
    }
    if (!isInside(resolved, realFolder))
        throw fileError(headerPath,
                        "data file '" + name + "' is outside the header's folder (refused)");
    struct stat st {};
    if (::stat(resolved.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
        throw fileError(headerPath, "data file '" + name + "' is not a regular file");
    return resolved;
}

bool endsWith(const std::string& text, const std::string& suffix) {
    return text.size() >= suffix.size() &&
           text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::string lowerCase(std::string text) {
    std::transform(text.begin(), text.end(), text.begin(),
                   [](unsigned char c) { return char(std::tolower(c)); });
    return text;
}

} // namespace svr
