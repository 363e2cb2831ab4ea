// Helpers for the reader tests (and the reader benchmark): a temporary folder, byte encoding of
// voxel values in either order, gzip, NIfTI-1 headers, and an in-memory VolumeSource.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "volume/volume_source.h"

namespace svr::test {

// A fresh folder under the test temp dir, removed with everything in it at the end of scope.
class TempFolder {
public:
    TempFolder();
    ~TempFolder();
    TempFolder(const TempFolder&) = delete;
    TempFolder& operator=(const TempFolder&) = delete;
    const std::string& path() const { return mPath; }
    std::string file(const std::string& name) const { return mPath + "/" + name; }

private:
    std::string mPath;
};

void writeFile(const std::string& path, const std::string& bytes);
std::string readFile(const std::string& path);
// A complete gzip stream (RFC 1952) of `bytes`.
std::string gzip(const std::string& bytes, int level = 6);

// Values of type T as bytes, little or big endian.
template <typename T> std::string encode(const std::vector<T>& values, bool bigEndian) {
    std::string out(values.size() * sizeof(T), '\0');
    for (std::size_t i = 0; i < values.size(); ++i) {
        unsigned char b[sizeof(T)];
        std::memcpy(b, &values[i], sizeof(T));
        for (std::size_t k = 0; k < sizeof(T); ++k)
            out[i * sizeof(T) + k] = char(bigEndian ? b[sizeof(T) - 1 - k] : b[k]);
    }
    return out;
}

struct NiftiSpec {
    std::int16_t dims[8] = {3, 1, 1, 1, 1, 1, 1, 1};
    std::int16_t intentCode = 0; // 1002: labels
    std::int16_t datatype = 2;
    std::int16_t bitpix = 8;
    float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    float voxOffset = 352;
    float sclSlope = 0;
    float sclInter = 0;
    std::int16_t qformCode = 0, sformCode = 0;
    float quatern[6] = {0, 0, 0, 0, 0, 0}; // b, c, d, qoffset x, y, z
    float srow[3][4] = {{0, 0, 0, 0}, {0, 0, 0, 0}, {0, 0, 0, 0}};
    const char* magic = "n+1";
    bool bigEndian = false;
    std::int32_t sizeofHdr = 348;
};

// The header plus 4 extension bytes (352 bytes), zero padded up to voxOffset when larger.
std::string niftiHeader(const NiftiSpec& spec);

// A volume held in memory, for the writer and the benchmarks.
class MemorySource : public VolumeSource {
public:
    MemorySource(VolumeInfo info, std::vector<std::uint16_t> values);
    const VolumeInfo& info() const override { return mInfo; }
    void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) override;
    void rewind() override {}
    std::uint64_t sourceBytes() const override { return mValues.size() * 2; }
    // Makes readSlices throw once slice `z` is reached (to test that no partial file is left).
    void failAtSlice(std::int64_t z) { mFailAt = z; }

private:
    VolumeInfo mInfo;
    std::vector<std::uint16_t> mValues;
    std::int64_t mFailAt = -1;
};

// Every stored value of `source`, read `slab` slices at a time from z = 0.
std::vector<std::uint16_t> readAll(VolumeSource& source, std::int64_t slab = 1 << 30);

} // namespace svr::test
