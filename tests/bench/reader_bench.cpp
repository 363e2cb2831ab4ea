// Reader throughput: one deterministic CT-like 512x512x400 uint8 volume written as raw, NRRD raw,
// NRRD gzip and NIfTI .nii.gz, then read in full through openVolume in the slabs a consumer uses.
// Prints file size, seconds (median of 3 after a warm-up) and MB/s of voxel data.
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "core/hash.h"
#include "core/error.h"
#include "readers/nrrd_writer.h"
#include "readers/open_volume.h"
#include "test_files.h"

namespace {

using namespace svr;

constexpr std::int64_t kW = 512, kH = 512, kD = 400;

std::uint32_t hash(std::uint32_t x) { return mix32(x); }

// Air, skin and soft tissue, a bone shell and a brain inside it, plus a little noise.
std::uint8_t ctVoxel(std::int64_t x, std::int64_t y, std::int64_t z) {
    const double u = (double(x) + 0.5) / kW * 2 - 1, v = (double(y) + 0.5) / kH * 2 - 1,
                 w = (double(z) + 0.5) / kD * 2 - 1;
    const double r = std::sqrt(u * u / 0.81 + v * v / 0.64 + w * w / 0.9);
    double value = 5;
    if (r < 1.0) value = 100;
    if (r < 0.92) value = 225;
    if (r < 0.85) value = 120 + 10 * std::sin(u * 9) * std::cos(v * 7);
    const std::uint32_t n = hash(std::uint32_t(x + kW * (y + kH * z)));
    value += double(n % 17) - 8.0;
    return std::uint8_t(std::clamp(value, 0.0, 255.0));
}

class CtSource : public VolumeSource {
public:
    CtSource() {
        mInfo.dims = {{kW, kH, kD}};
        mInfo.spacing = {{0.5, 0.5, 0.8}};
        mInfo.storedBits = 8;
        mInfo.name = "bench-ct";
    }
    const VolumeInfo& info() const override { return mInfo; }
    void readSlices(std::int64_t z0, std::int64_t count, std::uint16_t* out) override {
        for (std::int64_t z = z0; z < z0 + count; ++z)
            for (std::int64_t y = 0; y < kH; ++y)
                for (std::int64_t x = 0; x < kW; ++x)
                    *out++ = ctVoxel(x, y, z);
    }
    void rewind() override {}
    std::uint64_t sourceBytes() const override { return std::uint64_t(kW * kH * kD); }

private:
    VolumeInfo mInfo;
};

std::vector<unsigned char> sliceBytes(CtSource& source, std::int64_t z) {
    std::vector<std::uint16_t> values(std::size_t(kW * kH));
    source.readSlices(z, 1, values.data());
    return std::vector<unsigned char>(values.begin(), values.end());
}

void writeRaw(CtSource& source, const std::string& path) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) throw fileError(path, "cannot create");
    for (std::int64_t z = 0; z < kD; ++z) {
        auto bytes = sliceBytes(source, z);
        std::fwrite(bytes.data(), 1, bytes.size(), f);
    }
    if (std::fclose(f) != 0) throw fileError(path, "cannot write");
}

void writeNiftiGz(CtSource& source, const std::string& path) {
    test::NiftiSpec spec;
    spec.dims[1] = kW, spec.dims[2] = kH, spec.dims[3] = std::int16_t(kD);
    spec.pixdim[1] = 0.5f, spec.pixdim[2] = 0.5f, spec.pixdim[3] = 0.8f;
    const std::string header = test::niftiHeader(spec);
    gzFile gz = gzopen(path.c_str(), "wb6");
    if (!gz) throw fileError(path, "cannot create");
    gzwrite(gz, header.data(), unsigned(header.size()));
    for (std::int64_t z = 0; z < kD; ++z) {
        auto bytes = sliceBytes(source, z);
        gzwrite(gz, bytes.data(), unsigned(bytes.size()));
    }
    if (gzclose(gz) != Z_OK) throw fileError(path, "cannot write");
}

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// A full read in the slabs computeStats uses; the sum keeps the work observable.
std::uint64_t readThrough(const std::string& path, const OpenOptions& options) {
    auto source = openVolume(path, options);
    const VolumeInfo& info = source->info();
    const std::int64_t slab = std::max<std::int64_t>(1, (1 << 24) / info.sliceVoxels());
    std::vector<std::uint16_t> buffer(std::size_t(slab * info.sliceVoxels()));
    std::uint64_t sum = 0;
    for (std::int64_t z = 0; z < info.dims[2]; z += slab) {
        const std::int64_t count = std::min(slab, info.dims[2] - z);
        source->readSlices(z, count, buffer.data());
        for (std::size_t i = 0; i < std::size_t(count * info.sliceVoxels()); ++i)
            sum += buffer[i];
    }
    return sum;
}

struct Input {
    const char* format;
    std::string path;
    OpenOptions options;
};

} // namespace

int main() {
    try {
        test::TempFolder dir;
        CtSource source;
        std::vector<Input> inputs(4);
        inputs[0] = {"raw", dir.file("ct.raw"), {}};
        inputs[0].options.rawDims = {{kW, kH, kD}};
        inputs[1] = {"nrrd raw", dir.file("ct.nrrd"), {}};
        inputs[2] = {"nrrd gzip", dir.file("ct-gz.nrrd"), {}};
        inputs[3] = {"nifti .nii.gz", dir.file("ct.nii.gz"), {}};
        auto start = std::chrono::steady_clock::now();
        writeRaw(source, inputs[0].path);
        writeNrrd(source, inputs[1].path);
        NrrdWriteOptions gz;
        gz.gzip = true;
        writeNrrd(source, inputs[2].path, gz);
        writeNiftiGz(source, inputs[3].path);
        std::printf("reader_bench: %lldx%lldx%lld uint8 CT-like volume (%.1f MB of voxels), files "
                    "written in %.1f s\n",
                    (long long)kW, (long long)kH, (long long)kD, double(kW * kH * kD) / 1e6,
                    seconds(start));
        std::printf("%-14s %9s %9s %10s   %s\n", "format", "file MB", "seconds", "MB/s",
                    "checksum");
        const double voxelMb = double(kW * kH * kD) / 1e6;
        for (const Input& in : inputs) {
            std::uint64_t sum = readThrough(in.path, in.options); // warm-up (and page cache)
            std::vector<double> times;
            for (int run = 0; run < 3; ++run) {
                auto t0 = std::chrono::steady_clock::now();
                if (readThrough(in.path, in.options) != sum)
                    throw Error(in.path + ": reads differ");
                times.push_back(seconds(t0));
            }
            std::sort(times.begin(), times.end());
            const double fileMb = double(std::filesystem::file_size(in.path)) / 1e6;
            std::printf("%-14s %9.1f %9.3f %10.1f   %llu\n", in.format, fileMb, times[1],
                        voxelMb / times[1], (unsigned long long)sum);
        }
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "reader_bench: error: %s\n", e.what());
        return 1;
    }
}
