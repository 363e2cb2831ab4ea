// Generation rate of the phantoms, one thread: a table of Mvoxel/s per kind and size. The
// builder reads the statues size (6.6 G voxels) straight from the labels phantom, so its rate
// bounds the build time.
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include "phantoms/phantom.h"

namespace {

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

// Renders `slices` slices spread over the depth (all of them when slices >= depth).
void bench(const std::string& name, std::array<std::int64_t, 3> dims, std::int64_t slices) {
    svr::PhantomPtr p = svr::createPhantom(name, dims);
    const std::int64_t depth = dims[2], n = std::min(slices, depth);
    std::vector<std::uint16_t> slice(std::size_t(p->info().sliceVoxels()));
    std::uint64_t checksum = 0;
    auto start = std::chrono::steady_clock::now();
    for (std::int64_t i = 0; i < n; ++i) {
        std::int64_t z = n == depth ? i : (i * depth) / n + depth / (2 * n);
        p->renderSlice(z, slice.data());
        checksum += slice[slice.size() / 2 + std::size_t(i)];
    }
    double t = seconds(start);
    double voxels = double(n) * double(p->info().sliceVoxels());
    std::printf("%-8s %5lldx%5lldx%5lld %6lld  %9.3f %10.1f %12.1f   (%llu)\n", name.c_str(),
                (long long)dims[0], (long long)dims[1], (long long)dims[2], (long long)n, t,
                voxels / t / 1e6, double(p->info().voxelCount()) / (voxels / t),
                (unsigned long long)checksum);
}

} // namespace

int main(int argc, char** argv) {
    bool quick = argc > 1 && std::string(argv[1]) == "--quick";
    std::printf("%-8s %17s %6s  %9s %10s %12s\n", "phantom", "size", "slices", "seconds",
                "Mvoxel/s", "whole (s)");
    const std::array<std::int64_t, 3> ct{512, 512, 400}, statues{1911, 1908, 1813};
    for (const char* name : {"ct", "labels", "sheets", "shells"})
        bench(name, ct, quick ? 40 : 400);
    bench("labels", statues, quick ? 8 : 48);
    bench("ct", statues, quick ? 4 : 16);
    return 0;
}
