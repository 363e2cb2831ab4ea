#include "readers/nrrd_writer.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/progress.h"

namespace svr {
namespace {

// Shortest text that reads back as the same double.
std::string formatNumber(double v) {
    char buf[40];
    for (int precision = 6; precision <= 17; ++precision) {
        std::snprintf(buf, sizeof buf, "%.*g", precision, v);
        if (std::strtod(buf, nullptr) == v) break;
    }
    return buf;
}

std::string vectorText(const std::array<double, 3>& v) {
    return "(" + formatNumber(v[0]) + "," + formatNumber(v[1]) + "," + formatNumber(v[2]) + ")";
}

// Key/value lines are one line each: newlines in user text would end the header early.
std::string oneLine(std::string text) {
    for (char& c : text)
        if (c == '\n' || c == '\r') c = ' ';
    return text;
}

std::string baseName(const std::string& path) {
    auto slash = path.find_last_of('/');
    return slash == std::string::npos ? path : path.substr(slash + 1);
}

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

bool needsSpaceFields(const VolumeInfo& info) {
    for (int a = 0; a < 3; ++a) {
        if (info.origin[a] != 0.0) return true;
        for (int b = 0; b < 3; ++b)
            if (info.directions[a][b] != (a == b ? 1.0 : 0.0)) return true;
    }
    return false;
}

std::string headerText(const VolumeInfo& info, const NrrdWriteOptions& options,
                       const std::string& dataFile) {
    std::ostringstream h;
    const bool wide = info.storedBits == 16;
    h << "NRRD0004\n# written by svr\n";
    h << "type: " << (wide ? "uint16" : "uint8") << "\n";
    h << "dimension: 3\n";
    h << "sizes: " << info.dims[0] << " " << info.dims[1] << " " << info.dims[2] << "\n";
    if (needsSpaceFields(info)) {
        h << "space: left-posterior-superior\nspace directions:";
        for (int a = 0; a < 3; ++a) {
            std::array<double, 3> d{};
            for (int b = 0; b < 3; ++b)
                d[b] = info.directions[a][b] * info.spacing[a];
            h << " " << vectorText(d);
        }
        h << "\nspace origin: " << vectorText(info.origin) << "\n";
    } else {
        h << "spacings: " << formatNumber(info.spacing[0]) << " " << formatNumber(info.spacing[1])
          << " " << formatNumber(info.spacing[2]) << "\n";
    }
    h << "kinds: domain domain domain\n";
    if (wide) h << "endian: " << toString(options.order) << "\n";
    h << "encoding: " << (options.gzip ? "gzip" : "raw") << "\n";
    if (!dataFile.empty()) h << "data file: " << dataFile << "\n";
    if (info.kind == VolumeKind::Label) h << "svr_kind:=label\n";
    h << "svr_rescale_slope:=" << formatNumber(info.mapping.slope) << "\n";
    h << "svr_rescale_intercept:=" << formatNumber(info.mapping.intercept) << "\n";
    if (!info.mapping.unit.empty()) h << "svr_unit:=" << oneLine(info.mapping.unit) << "\n";
    if (!info.name.empty()) h << "svr_name:=" << oneLine(info.name) << "\n";
    for (const LabelInfo& label : info.labels) {
        h << "svr_label_" << label.value << ":=" << oneLine(label.name) << "|" << int(label.rgba[0])
          << "," << int(label.rgba[1]) << "," << int(label.rgba[2]) << "," << int(label.rgba[3])
          << "\n";
    }
    h << "\n";
    return h.str();
}

// A file being written: bytes go to PATH.tmp-PID and become PATH only on commit().
class PendingFile {
public:
    PendingFile(std::string path, bool gzip, int level)
        : mPath(std::move(path)), mTemp(mPath + ".tmp-" + std::to_string(::getpid())),
          mGzipLevel(level), mGzip(gzip) {
        mFd = ::open(mTemp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
        if (mFd < 0) throw fileError(mPath, "cannot create: " + errnoText());
    }
    ~PendingFile() {
        if (mGz)
            gzclose(mGz);
        else if (mFd >= 0)
            ::close(mFd);
        if (!mCommitted) ::unlink(mTemp.c_str());
    }
    PendingFile(const PendingFile&) = delete;
    PendingFile& operator=(const PendingFile&) = delete;

    // Bytes before the compressed part (the attached header) are written as they are.
    void writePlain(const std::string& bytes) { writeFd(bytes.data(), bytes.size()); }

    void writeData(const void* data, std::size_t size) {
        if (!mGzip) return writeFd(data, size);
        if (!mGz) {
            std::string mode = "wb" + std::to_string(std::clamp(mGzipLevel, 1, 9));
            mGz = gzdopen(mFd, mode.c_str());
            if (!mGz) throw fileError(mPath, "cannot start gzip stream");
            mFd = -1; // owned by mGz now
            gzbuffer(mGz, 1 << 18);
        }
        const char* p = static_cast<const char*>(data);
        while (size > 0) {
            unsigned chunk = unsigned(std::min<std::size_t>(size, 1u << 30));
            if (gzwrite(mGz, p, chunk) != int(chunk)) {
                int code = 0;
                throw fileError(mPath, std::string("gzip write failed: ") + gzerror(mGz, &code));
            }
            p += chunk;
            size -= chunk;
        }
    }

    void commit() {
        if (mGzip && !mGz) writeData(nullptr, 0); // an empty gzip stream is still a stream
        if (mGz) {
            int rc = gzclose(mGz);
            mGz = nullptr;
            if (rc != Z_OK) throw fileError(mPath, "cannot finish gzip stream (disk full?)");
        } else {
            if (::fsync(mFd) != 0 && errno != EINVAL)
                throw fileError(mPath, "cannot write: " + errnoText());
            int rc = ::close(mFd);
            mFd = -1;
            if (rc != 0) throw fileError(mPath, "cannot write: " + errnoText());
        }
        if (::rename(mTemp.c_str(), mPath.c_str()) != 0)
            throw fileError(mPath, "cannot rename temporary file into place: " + errnoText());
        mCommitted = true;
    }

private:
    void writeFd(const void* data, std::size_t size) {
        const char* p = static_cast<const char*>(data);
        while (size > 0) {
            ssize_t n = ::write(mFd, p, size);
            if (n < 0 && errno == EINTR) continue;
            if (n <= 0) throw fileError(mPath, "cannot write: " + errnoText());
            p += n;
            size -= std::size_t(n);
        }
    }

    std::string mPath;
    std::string mTemp;
    int mGzipLevel;
    bool mGzip;
    int mFd = -1;
    gzFile mGz = nullptr;
    bool mCommitted = false;
};

// Stored values as bytes in the file's order: 8-bit data as one byte per voxel.
void encodeSlab(const std::vector<std::uint16_t>& values, const VolumeInfo& info, ByteOrder order,
                std::vector<unsigned char>& bytes, const std::string& path) {
    if (info.storedBits == 8) {
        bytes.resize(values.size());
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (values[i] > 255)
                throw fileError(path, "the source gave stored value " + std::to_string(values[i]) +
                                          " for 8-bit data");
            bytes[i] = static_cast<unsigned char>(values[i]);
        }
        return;
    }
    bytes.resize(values.size() * 2);
    const int hi = order == ByteOrder::Big ? 0 : 1;
    for (std::size_t i = 0; i < values.size(); ++i) {
        bytes[2 * i + std::size_t(hi)] = static_cast<unsigned char>(values[i] >> 8);
        bytes[2 * i + std::size_t(1 - hi)] = static_cast<unsigned char>(values[i] & 0xff);
    }
}

void streamVoxels(VolumeSource& source, PendingFile& out, const NrrdWriteOptions& options,
                  const std::string& path) {
    const VolumeInfo& info = source.info();
    const std::int64_t slab =
        std::max<std::int64_t>(1, (std::int64_t(1) << 22) / info.sliceVoxels());
    std::unique_ptr<ProgressBar> bar;
    if (options.showProgress)
        bar = std::make_unique<ProgressBar>("write", std::uint64_t(info.dims[2]), "slices");
    std::vector<std::uint16_t> values;
    std::vector<unsigned char> bytes;
    source.rewind();
    for (std::int64_t z = 0; z < info.dims[2]; z += slab) {
        const std::int64_t count = std::min(slab, info.dims[2] - z);
        values.resize(std::size_t(count * info.sliceVoxels()));
        source.readSlices(z, count, values.data());
        encodeSlab(values, info, options.order, bytes, path);
        out.writeData(bytes.data(), bytes.size());
        if (bar) bar->add(std::uint64_t(count));
    }
    if (bar) bar->finish();
}

} // namespace

std::string detachedDataPath(const std::string& headerPath, bool gzip) {
    std::string stem = headerPath;
    for (const char* ext : {".nhdr", ".nrrd"})
        if (endsWith(stem, ext)) stem.resize(stem.size() - std::string(ext).size());
    return stem + (gzip ? ".raw.gz" : ".raw");
}

void writeNrrd(VolumeSource& source, const std::string& path, const NrrdWriteOptions& options) {
    const VolumeInfo& info = source.info();
    validate(info, path);
    if (!options.detached) {
        PendingFile file(path, options.gzip, options.gzipLevel);
        file.writePlain(headerText(info, options, ""));
        streamVoxels(source, file, options, path);
        file.commit();
        return;
    }
    const std::string dataPath = detachedDataPath(path, options.gzip);
    if (dataPath == path)
        throw fileError(path, "detached header and data file would be the same file");
    PendingFile data(dataPath, options.gzip, options.gzipLevel);
    streamVoxels(source, data, options, dataPath);
    PendingFile header(path, false, 0);
    header.writePlain(headerText(info, options, baseName(dataPath)));
    data.commit();
    header.commit();
}

} // namespace svr
