#include "readers/layout_source.h"

#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <vector>

#include "core/error.h"
#include "readers/file_io.h"

namespace svr {

const char* toString(Encoding encoding) {
    return encoding == Encoding::Raw ? "raw" : "gzip";
}

namespace {

constexpr bool kHostLittle = __BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__;
constexpr std::size_t kChunkVoxels = std::size_t(1) << 20; // bounds the reader's own buffer
// Deflate never compresses better than about 1032:1, so a gzip stream of N bytes cannot hold more.
constexpr std::uint64_t kMaxDeflateRatio = 1032;

// Random access to the voxel bytes of a layout: pread for raw files, a forward-only zlib stream
// (reopened to go back) for gzip. Positions count from the first voxel.
class VoxelStream {
public:
    explicit VoxelStream(const VoxelLayout& layout) : mLayout(layout) { open(); }
    ~VoxelStream() { close(); }
    VoxelStream(const VoxelStream&) = delete;
    VoxelStream& operator=(const VoxelStream&) = delete;

    void read(std::uint64_t pos, unsigned char* dst, std::size_t size) {
        if (mLayout.encoding == Encoding::Raw) return readRaw(pos, dst, size);
        if (pos < mPos) {
            close();
            open();
        }
        while (mPos < pos) {
            std::size_t step = std::size_t(std::min<std::uint64_t>(pos - mPos, sizeof mScratch));
            gzipRead(mScratch, step);
        }
        gzipRead(dst, size);
    }

private:
    void open() {
        mFd = ::open(mLayout.dataPath.c_str(), O_RDONLY | O_CLOEXEC);
        if (mFd < 0) throw fileError(mLayout.dataPath, "cannot open: " + errnoText());
        if (mLayout.encoding == Encoding::Raw) return;
        if (::lseek(mFd, off_t(mLayout.dataOffset), SEEK_SET) < 0)
            throw fileError(mLayout.dataPath, "cannot seek: " + errnoText());
        mGz = gzdopen(mFd, "rb");
        if (!mGz) throw fileError(mLayout.dataPath, "cannot start reading the gzip stream");
        mFd = -1;
        gzbuffer(mGz, 1 << 18);
        // The header bytes inside the stream (NIfTI's vox_offset) are not voxels.
        mPos = 0;
        std::uint64_t skip = mLayout.streamSkip;
        while (skip > 0) {
            std::size_t step = std::size_t(std::min<std::uint64_t>(skip, sizeof mScratch));
            gzipRead(mScratch, step, true);
            skip -= step;
        }
        mPos = 0;
    }

    void close() {
        if (mGz) gzclose(mGz);
        if (mFd >= 0) ::close(mFd);
        mGz = nullptr;
        mFd = -1;
    }

    void readRaw(std::uint64_t pos, unsigned char* dst, std::size_t size) {
        std::uint64_t at = mLayout.dataOffset + pos;
        while (size > 0) {
            ssize_t n = ::pread(mFd, dst, size, off_t(at));
            if (n < 0 && errno == EINTR) continue;
            if (n < 0) throw fileError(mLayout.dataPath, "cannot read: " + errnoText());
            if (n == 0)
                throw fileError(mLayout.dataPath, "file ends early (at byte " + std::to_string(at) +
                                                      ", inside the voxel data)");
            dst += n;
            at += std::uint64_t(n);
            size -= std::size_t(n);
        }
    }

    void gzipRead(unsigned char* dst, std::size_t size, bool inSkip = false) {
        while (size > 0) {
            unsigned step = unsigned(std::min<std::size_t>(size, 1u << 30));
            int n = gzread(mGz, dst, step);
            if (n < 0) {
                int code = Z_OK;
                throw fileError(mLayout.dataPath,
                                std::string("gzip data is corrupt (") + gzerror(mGz, &code) + ")");
            }
            if (n == 0) {
                int code = Z_OK;
                const char* message = gzerror(mGz, &code);
                if (code != Z_OK && code != Z_BUF_ERROR)
                    throw fileError(mLayout.dataPath,
                                    std::string("gzip data is corrupt (") + message + ")");
                throw fileError(mLayout.dataPath,
                                inSkip ? std::string("gzip stream ends before the voxel data")
                                       : "gzip stream ends early (after " + std::to_string(mPos) +
                                             " of " + std::to_string(mLayout.dataBytes()) +
                                             " bytes of voxel data)");
            }
            dst += n;
            mPos += std::uint64_t(n);
            size -= std::size_t(n);
        }
    }

    const VoxelLayout& mLayout;
    int mFd = -1;
    gzFile mGz = nullptr;
    std::uint64_t mPos = 0;
    unsigned char mScratch[1 << 16];
};

// Whether a voxel value is a label svr can store: an integer in 0..65535 (NaN is not).
template <typename T> bool isLabel(T v) {
    if constexpr (std::is_floating_point_v<T>)
        return v >= 0 && v <= 65535 && v == std::floor(v);
    else if constexpr (std::is_signed_v<T>)
        return v >= 0 && (sizeof(T) <= 2 || v <= 65535);
    else
        return sizeof(T) <= 2 || v <= 65535;
}

template <typename T> inline T load(const unsigned char* p, bool swap) {
    T v;
    if constexpr (sizeof(T) == 1) {
        std::memcpy(&v, p, 1);
    } else if constexpr (sizeof(T) == 2) {
        std::uint16_t u;
        std::memcpy(&u, p, 2);
        if (swap) u = __builtin_bswap16(u);
        std::memcpy(&v, &u, 2);
    } else if constexpr (sizeof(T) == 4) {
        std::uint32_t u;
        std::memcpy(&u, p, 4);
        if (swap) u = __builtin_bswap32(u);
        std::memcpy(&v, &u, 4);
    } else {
        static_assert(sizeof(T) == 8, "voxels of 1, 2, 4 or 8 bytes");
        std::uint64_t u;
        std::memcpy(&u, p, 8);
        if (swap) u = __builtin_bswap64(u);
        std::memcpy(&v, &u, 8);
    }
    return v;
}

class LayoutSource final : public VolumeSource {
public:
    explicit LayoutSource(const VoxelLayout& layout) : mLayout(layout) {
        checkLayout();
        mInfo = buildInfo();
        mStream = std::make_unique<VoxelStream>(mLayout);
        if (needsRange()) rangePrePass();
        mInfo.mapping = buildMapping();
        validate(mInfo, mLayout.path);
    }

    const VolumeInfo& info() const override { return mInfo; }

    void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) override {
        if (z0 < 0 || count < 0 || z0 + count > mInfo.dims[2])
            throw fileError(mLayout.path, "slices " + std::to_string(z0) + ".." +
                                              std::to_string(z0 + count) +
                                              " are outside the volume (depth " +
                                              std::to_string(mInfo.dims[2]) + ")");
        std::uint64_t first = std::uint64_t(z0 * mInfo.sliceVoxels());
        std::uint64_t total = std::uint64_t(count * mInfo.sliceVoxels());
        if (mLayout.type == VoxelType::UInt16 || mLayout.type == VoxelType::Int16)
            return readWide(first, std::size_t(total), out);
        forEachChunk(first, total,
                     [&](const unsigned char* bytes, std::uint64_t index, std::size_t n) {
                         convert(bytes, index, n, out + (index - first));
                     });
    }

    // 16-bit data needs no second buffer: read straight into `out` and fix it up in place
    // (int16 + 32768 is the sign bit flipped).
    void readWide(std::uint64_t first, std::size_t total, std::uint16_t* out) {
        mStream->read(first * 2, reinterpret_cast<unsigned char*>(out), total * 2);
        if ((mLayout.order == ByteOrder::Little) != kHostLittle)
            for (std::size_t k = 0; k < total; ++k)
                out[k] = __builtin_bswap16(out[k]);
        if (mLayout.type == VoxelType::UInt16) return;
        if (mInfo.kind == VolumeKind::Scalar) {
            for (std::size_t k = 0; k < total; ++k)
                out[k] ^= 0x8000u;
            return;
        }
        for (std::size_t k = 0; k < total; ++k)
            if (out[k] & 0x8000u) badLabel(std::int16_t(out[k]), first + k);
    }

    void rewind() override {} // positions are explicit: the stream reopens itself to go back

    std::uint64_t sourceBytes() const override { return mSourceBytes; }

    // A scalar mapped over its range: its minimum is stored as 0, its maximum as max - min
    // (exact integers) or 65535.
    std::optional<StoredRange> storedRange() const override {
        if (!needsRange() || mInfo.kind == VolumeKind::Label) return std::nullopt;
        if (!(mMax > mMin)) return StoredRange{0, 0};
        return StoredRange{0, exactIntegers() ? std::uint32_t(mMax - mMin) : 65535u};
    }

private:
    // Everything a header may lie about is checked here, before the caller allocates slabs.
    void checkLayout() {
        VolumeInfo probe = mLayout.info;
        probe.storedBits = 16;
        probe.mapping = ValueMapping{};
        validate(probe, mLayout.path);
        if (!std::isfinite(mLayout.fileSlope) || !std::isfinite(mLayout.fileIntercept) ||
            mLayout.fileSlope == 0)
            throw fileError(mLayout.path,
                            "rescale slope/intercept must be finite with a non-zero slope");
        const std::uint64_t fileSize = regularFileSize(mLayout.dataPath);
        const std::uint64_t need = mLayout.dataBytes();
        if (mLayout.dataOffset > fileSize)
            throw fileError(mLayout.path, "voxel data offset " +
                                              std::to_string(mLayout.dataOffset) +
                                              " is past the end of the file (" +
                                              std::to_string(fileSize) + " bytes)");
        if (mLayout.encoding == Encoding::Raw) {
            if (need > fileSize - mLayout.dataOffset)
                throw fileError(
                    mLayout.dataPath,
                    "header says " + std::to_string(need) + " bytes of voxel data from offset " +
                        std::to_string(mLayout.dataOffset) + " but the file has only " +
                        std::to_string(fileSize) + " bytes (truncated file or wrong header)");
            mSourceBytes = need;
            return;
        }
        if (!hasGzipMagic(mLayout.dataPath, mLayout.dataOffset))
            throw fileError(mLayout.dataPath, "encoding is gzip but the data is not a gzip stream");
        const std::uint64_t compressed = fileSize - mLayout.dataOffset;
        if (mLayout.streamSkip > UINT64_MAX - need ||
            need + mLayout.streamSkip > compressed * kMaxDeflateRatio + 1024)
            throw fileError(mLayout.dataPath, "header says " + std::to_string(need) +
                                                  " bytes of voxel data but a gzip stream of " +
                                                  std::to_string(compressed) +
                                                  " bytes cannot hold that many (wrong header?)");
        mSourceBytes = compressed;
    }

    VolumeInfo buildInfo() const {
        VolumeInfo info = mLayout.info;
        info.sourceType = mLayout.type;
        info.sourceOrder = mLayout.order;
        info.storedBits = bytesPerVoxel(mLayout.type) == 1 ? 8 : 16;
        if (info.kind == VolumeKind::Label) info.mapping.unit.clear();
        return info;
    }

    bool isFloat() const {
        return mLayout.type == VoxelType::Float32 || mLayout.type == VoxelType::Float64;
    }
    // Types wider than the stored 16 bits: scalars are mapped by their range, so it must be
    // known before the first value is stored; float labels are checked for integers first.
    bool needsRange() const {
        if (mInfo.kind == VolumeKind::Label) return isFloat();
        return bytesPerVoxel(mLayout.type) > 2;
    }
    // Integers whose range spans at most 65536 values are stored exactly, as v - min.
    bool exactIntegers() const { return !isFloat() && mMax - mMin <= 65535.0L; }

    ValueMapping buildMapping() const {
        ValueMapping m;
        m.unit = mInfo.mapping.unit;
        if (mInfo.kind == VolumeKind::Label) return m;
        const double s = mLayout.fileSlope, i = mLayout.fileIntercept;
        m.slope = s;
        m.intercept = i;
        if (mLayout.type == VoxelType::Int8) m.intercept = i - 128.0 * s;
        if (mLayout.type == VoxelType::Int16) m.intercept = i - 32768.0 * s;
        if (needsRange()) {
            m.intercept = double(s * mMin + i);
            if (!exactIntegers() && mMax > mMin) m.slope = double(s * (mMax - mMin) / 65535.0L);
            // A range beyond what doubles map (denormal steps, or wider than the largest double).
            if (!(m.slope != 0.0 && std::isfinite(m.slope) && std::isfinite(m.toReal(0)) &&
                  std::isfinite(m.toReal(65535)))) {
                char text[96];
                std::snprintf(text, sizeof text, "%.9Lg..%.9Lg", mMin, mMax);
                throw fileError(mLayout.path, std::string("the values span ") + text +
                                                  ", a range that 16-bit steps cannot map back "
                                                  "to finite real values");
            }
        }
        return m;
    }

    // The range of the finite values (wide scalars; long double holds every 64-bit integer
    // exactly), and for float labels that every value is an integer label.
    template <typename T>
    void rangeOf(bool swap) {
        const bool label = mInfo.kind == VolumeKind::Label;
        bool any = false;
        long double lo = 0, hi = 0;
        forEachChunk(0, std::uint64_t(mInfo.voxelCount()),
                     [&](const unsigned char* bytes, std::uint64_t index, std::size_t n) {
                         for (std::size_t k = 0; k < n; ++k) {
                             const T v = load<T>(bytes + sizeof(T) * k, swap);
                             if (label) {
                                 if (!isLabel(v)) badLabel(v, index + k);
                                 continue;
                             }
                             if constexpr (std::is_floating_point_v<T>) {
                                 if (!std::isfinite(v)) continue;
                             }
                             const long double x = v;
                             if (!any) lo = hi = x;
                             any = true;
                             lo = x < lo ? x : lo;
                             hi = x > hi ? x : hi;
                         }
                     });
        mMin = lo;
        mMax = hi;
    }

    void rangePrePass() {
        const bool swap = (mLayout.order == ByteOrder::Little) != kHostLittle;
        switch (mLayout.type) {
        case VoxelType::UInt32: rangeOf<std::uint32_t>(swap); break;
        case VoxelType::Int32: rangeOf<std::int32_t>(swap); break;
        case VoxelType::UInt64: rangeOf<std::uint64_t>(swap); break;
        case VoxelType::Int64: rangeOf<std::int64_t>(swap); break;
        case VoxelType::Float32: rangeOf<float>(swap); break;
        case VoxelType::Float64: rangeOf<double>(swap); break;
        default: break;
        }
        mScale = mMax > mMin ? 65535.0 / (double(mMax) - double(mMin)) : 0.0;
        mScaleWide = mMax > mMin ? 65535.0L / (mMax - mMin) : 0.0L;
    }

    template <typename Fn>
    void forEachChunk(std::uint64_t firstVoxel, std::uint64_t voxels, Fn&& fn) {
        const std::size_t bpv = std::size_t(bytesPerVoxel(mLayout.type));
        for (std::uint64_t done = 0; done < voxels;) {
            std::size_t n = std::size_t(std::min<std::uint64_t>(kChunkVoxels, voxels - done));
            mChunk.resize(n * bpv);
            mStream->read((firstVoxel + done) * bpv, mChunk.data(), n * bpv);
            fn(mChunk.data(), firstVoxel + done, n);
            done += n;
        }
    }

    // A voxel value as an error shows it: integers exactly, floats to their precision.
    template <typename T>
    static std::string valueText(T v) {
        if constexpr (std::is_integral_v<T>) {
            return std::to_string(v);
        } else {
            char text[64];
            std::snprintf(text, sizeof text, sizeof(T) == 8 ? "%.17g" : "%.9g", double(v));
            return text;
        }
    }

    template <typename T>
    [[noreturn]] void badLabel(T value, std::uint64_t index) const {
        const std::uint64_t sx = std::uint64_t(mInfo.dims[0]),
                            sxy = std::uint64_t(mInfo.sliceVoxels());
        throw fileError(mLayout.path,
                        "label value " + valueText(value) + " at voxel (" +
                            std::to_string(index % sx) + "," + std::to_string(index % sxy / sx) +
                            "," + std::to_string(index / sxy) + ") is not an integer in 0..65535");
    }

    template <typename T, typename Map>
    void convertAs(const unsigned char* bytes, std::uint64_t index, std::size_t n,
                   std::uint16_t* out, Map map) {
        const bool swap = (mLayout.order == ByteOrder::Little) != kHostLittle;
        for (std::size_t k = 0; k < n; ++k)
            out[k] = map(load<T>(bytes + sizeof(T) * k, swap), index + k);
    }

    // A wide scalar by its range: exactly (v - min) for integers that fit, else scaled to
    // 0..65535 with NaN and -inf at 0 and +inf at 65535. 64-bit types subtract in long double,
    // which holds every 64-bit integer and the difference of any two doubles.
    template <typename T>
    void convertWide(const unsigned char* bytes, std::uint64_t index, std::size_t n,
                     std::uint16_t* out) {
        if (exactIntegers()) {
            const T lo = T(mMin);
            convertAs<T>(bytes, index, n, out,
                         [lo](T v, std::uint64_t) { return std::uint16_t(v - lo); });
            return;
        }
        using Real = std::conditional_t<sizeof(T) == 8, long double, double>;
        const Real lo = Real(mMin), scale = sizeof(T) == 8 ? Real(mScaleWide) : Real(mScale);
        convertAs<T>(bytes, index, n, out, [lo, scale](T v, std::uint64_t) {
            if constexpr (std::is_floating_point_v<T>) {
                if (v == std::numeric_limits<T>::infinity()) return std::uint16_t(65535);
            }
            const Real s = std::round((Real(v) - lo) * scale);
            if (!(s > 0)) return std::uint16_t(0); // NaN and -inf too
            return s >= Real(65535) ? std::uint16_t(65535) : std::uint16_t(s);
        });
    }

    // A label: an integer in 0..65535, whatever the type that holds it.
    template <typename T>
    void convertLabel(const unsigned char* bytes, std::uint64_t index, std::size_t n,
                      std::uint16_t* out) {
        convertAs<T>(bytes, index, n, out, [this](T v, std::uint64_t at) {
            if (!isLabel(v)) badLabel(v, at);
            return std::uint16_t(v);
        });
    }

    template <typename T>
    void convertTyped(const unsigned char* bytes, std::uint64_t index, std::size_t n,
                      std::uint16_t* out) {
        if (mInfo.kind == VolumeKind::Label) return convertLabel<T>(bytes, index, n, out);
        if constexpr (sizeof(T) > 2) {
            convertWide<T>(bytes, index, n, out);
        } else if constexpr (std::is_signed_v<T>) { // the sign bit flipped: + 128, + 32768
            constexpr int kShift = sizeof(T) == 1 ? 128 : 32768;
            convertAs<T>(bytes, index, n, out,
                         [](T v, std::uint64_t) { return std::uint16_t(int(v) + kShift); });
        } else {
            convertAs<T>(bytes, index, n, out, [](T v, std::uint64_t) { return std::uint16_t(v); });
        }
    }

    void convert(const unsigned char* bytes, std::uint64_t index, std::size_t n,
                 std::uint16_t* out) {
        switch (mLayout.type) {
        case VoxelType::UInt8: return convertTyped<std::uint8_t>(bytes, index, n, out);
        case VoxelType::Int8: return convertTyped<std::int8_t>(bytes, index, n, out);
        case VoxelType::UInt16: return convertTyped<std::uint16_t>(bytes, index, n, out);
        case VoxelType::Int16: return convertTyped<std::int16_t>(bytes, index, n, out);
        case VoxelType::UInt32: return convertTyped<std::uint32_t>(bytes, index, n, out);
        case VoxelType::Int32: return convertTyped<std::int32_t>(bytes, index, n, out);
        case VoxelType::UInt64: return convertTyped<std::uint64_t>(bytes, index, n, out);
        case VoxelType::Int64: return convertTyped<std::int64_t>(bytes, index, n, out);
        case VoxelType::Float32: return convertTyped<float>(bytes, index, n, out);
        case VoxelType::Float64: return convertTyped<double>(bytes, index, n, out);
        }
    }

    VoxelLayout mLayout;
    VolumeInfo mInfo;
    std::unique_ptr<VoxelStream> mStream;
    std::vector<unsigned char> mChunk;
    std::uint64_t mSourceBytes = 0;
    long double mMin = 0, mMax = 0; // wide scalars: the range of the finite values
    double mScale = 0;              // stored units per value, when not exact (32-bit types)
    long double mScaleWide = 0;     // the same for 64-bit types
};

} // namespace

VolumeSourcePtr openLayout(const VoxelLayout& layout) {
    return std::make_unique<LayoutSource>(layout);
}

} // namespace svr
