#include "test_files.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

namespace svr::test {

TempFolder::TempFolder() {
    static std::atomic<int> counter{0};
    const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = test ? std::string(test->test_suite_name()) + "_" + test->name() : "bench";
    std::replace(name.begin(), name.end(), '/', '_');
    std::string base = ::testing::TempDir();
    if (base.empty() || base.back() != '/') base += '/';
    mPath = base + "svr_readers_" + std::to_string(::getpid()) + "_" + std::to_string(counter++) +
            "_" + name;
    std::filesystem::remove_all(mPath);
    std::filesystem::create_directories(mPath);
}

TempFolder::~TempFolder() {
    std::error_code ec;
    std::filesystem::remove_all(mPath, ec);
}

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + path);
}

std::string readFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

std::string gzip(const std::string& bytes, int level) {
    z_stream z{};
    if (deflateInit2(&z, level, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK)
        throw std::runtime_error("deflateInit2");
    std::string out(deflateBound(&z, uLong(bytes.size())) + 64, '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(bytes.data()));
    z.avail_in = uInt(bytes.size());
    z.next_out = reinterpret_cast<Bytef*>(&out[0]);
    z.avail_out = uInt(out.size());
    int rc = deflate(&z, Z_FINISH);
    out.resize(z.total_out);
    deflateEnd(&z);
    if (rc != Z_STREAM_END) throw std::runtime_error("deflate");
    return out;
}

namespace {

template <typename T> void put(std::string& h, std::size_t at, T value, bool big) {
    std::string b = encode(std::vector<T>{value}, big);
    h.replace(at, b.size(), b);
}

} // namespace

std::string niftiHeader(const NiftiSpec& s) {
    std::string h(352, '\0');
    const bool big = s.bigEndian;
    put<std::int32_t>(h, 0, s.sizeofHdr, big);
    for (int i = 0; i < 8; ++i)
        put<std::int16_t>(h, 40 + 2 * std::size_t(i), s.dims[i], big);
    put<std::int16_t>(h, 68, s.intentCode, big);
    put<std::int16_t>(h, 70, s.datatype, big);
    put<std::int16_t>(h, 72, s.bitpix, big);
    for (int i = 0; i < 8; ++i)
        put<float>(h, 76 + 4 * std::size_t(i), s.pixdim[i], big);
    put<float>(h, 108, s.voxOffset, big);
    put<float>(h, 112, s.sclSlope, big);
    put<float>(h, 116, s.sclInter, big);
    h[123] = 2; // millimetres
    put<std::int16_t>(h, 252, s.qformCode, big);
    put<std::int16_t>(h, 254, s.sformCode, big);
    for (int i = 0; i < 6; ++i)
        put<float>(h, 256 + 4 * std::size_t(i), s.quatern[i], big);
    for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 4; ++c)
            put<float>(h, 280 + 16 * std::size_t(r) + 4 * std::size_t(c), s.srow[r][c], big);
    std::memcpy(&h[344], s.magic, std::min<std::size_t>(4, std::strlen(s.magic) + 1));
    if (s.voxOffset > 352) h.resize(std::size_t(s.voxOffset), '\0');
    return h;
}

MemorySource::MemorySource(VolumeInfo info, std::vector<std::uint16_t> values)
    : mInfo(std::move(info)), mValues(std::move(values)) {}

void MemorySource::readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) {
    if (mFailAt >= 0 && z0 + count > mFailAt) throw Error("memory source: failing on purpose");
    std::memcpy(out, mValues.data() + z0 * mInfo.sliceVoxels(),
                std::size_t(count * mInfo.sliceVoxels()) * 2);
}

std::vector<std::uint16_t> readAll(VolumeSource& source, std::int64_t slab) {
    const VolumeInfo& info = source.info();
    std::vector<std::uint16_t> all(std::size_t(info.voxelCount()));
    source.rewind();
    for (std::int64_t z = 0; z < info.dims[2]; z += slab) {
        std::int64_t count = std::min(slab, info.dims[2] - z);
        source.readSlices(z, count, all.data() + z * info.sliceVoxels());
    }
    return all;
}

} // namespace svr::test
