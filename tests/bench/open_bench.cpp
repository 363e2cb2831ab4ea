// Opening a dataset (issue 9): the time BrickStore::open takes, cold (every file of the
// dataset dropped from the OS page cache first) and warm, with the page guard (open reads the
// meta page and the metadata and node-index records) against the full page scan svr did
// before (StoreOptions::scanPages), and the time of the first bricks read after a cold open,
// where the guard's work moved to. Prints the median of --runs runs, modes alternating. Usage:
//   open_bench DATASET_DIR [--runs 5] [--reads 256]
#include <fcntl.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "core/args.h"
#include "core/error.h"
#include "core/tool_main.h"
#include "store/brick_store.h"
#include "store/page_guard.h"
#include "store/store_format.h"

namespace {

using namespace svr;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double ms(Clock::time_point since) {
    return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

// Cold: the kernel forgets the dataset's pages (they are clean, so it can).
void dropFromPageCache(const fs::path& dir) {
    for (const auto& entry : fs::directory_iterator(dir)) {
        if (!entry.is_regular_file()) continue;
        const int fd = ::open(entry.path().c_str(), O_RDONLY | O_CLOEXEC);
        if (fd < 0) throw Error(entry.path().string() + ": cannot open to drop it from the cache");
        ::posix_fadvise(fd, 0, 0, POSIX_FADV_DONTNEED);
        ::close(fd);
    }
}

// `count` existing nearest level-0 bricks spread evenly over the volume, the same each run.
std::vector<BrickKey> spreadKeys(const BrickStore& store, int count) {
    std::vector<BrickKey> all;
    const auto& b = store.geometry().bricks[0];
    for (std::uint32_t z = 0; z < b[2]; ++z)
        for (std::uint32_t y = 0; y < b[1]; ++y)
            for (std::uint32_t x = 0; x < b[0]; ++x) {
                BrickKey k{Method::Nearest, 0, x, y, z};
                if (store.node(k).exists()) all.push_back(k);
            }
    std::vector<BrickKey> out;
    const std::size_t n = std::min(all.size(), std::size_t(std::max(0, count)));
    for (std::size_t i = 0; i < n; ++i)
        out.push_back(all[i * all.size() / n]);
    return out;
}

struct Times {
    std::vector<double> cold, warm, reads;
};

int run(int argc, char** argv) {
    Args args(argc, argv, {});
    args.allowOnly({"runs", "reads"});
    if (args.positionals().size() != 1)
        throw Error("usage: open_bench DATASET_DIR [--runs 5] [--reads 256]");
    const std::string dir = args.positionals()[0];
    const int runs = int(args.integer("runs", 5));
    const int reads = int(args.integer("reads", 256));
    if (runs < 1) throw Error("--runs must be at least 1");

    const store::PageGuard probe(fs::path(dir) / store::kDatabaseFile);
    std::vector<BrickKey> keys = spreadKeys(*BrickStore::open(dir), reads);

    Times times[2]; // 0: page guard, 1: full scan
    for (int r = 0; r < runs; ++r) {
        for (int mode = 0; mode < 2; ++mode) {
            StoreOptions options;
            options.scanPages = mode == 1;
            dropFromPageCache(dir);
            auto t0 = Clock::now();
            auto store = BrickStore::open(dir, options);
            times[mode].cold.push_back(ms(t0));
            t0 = Clock::now();
            for (const BrickKey& k : keys)
                store->brick(k);
            times[mode].reads.push_back(ms(t0));
            store.reset();
            t0 = Clock::now();
            store = BrickStore::open(dir, options);
            times[mode].warm.push_back(ms(t0));
        }
    }
    // The guard's own cost on a read, its pages in the OS cache (they are, after the runs).
    std::vector<double> perCheck;
    for (int r = 0; r < runs; ++r) {
        auto t0 = Clock::now();
        for (const BrickKey& k : keys)
            if (!probe.check(store::brickDbKey(k)).empty())
                throw Error(dir + ": the guard refused a brick");
        perCheck.push_back(ms(t0) * 1000.0 / double(std::max<std::size_t>(1, keys.size())));
    }

    std::printf("dataset %s: bricks.db %.2f GB (%llu pages of %u B); median of %d runs\n",
                dir.c_str(), double(probe.pageCount()) * probe.pageSize() / 1e9,
                (unsigned long long)probe.pageCount(), probe.pageSize(), runs);
    std::printf("%-26s %14s %14s %22s\n", "open", "cold ms", "warm ms",
                ("then " + std::to_string(keys.size()) + " reads, ms").c_str());
    const char* names[2] = {"page guard (default)", "full scan (scanPages)"};
    for (int mode = 0; mode < 2; ++mode)
        std::printf("%-26s %14.1f %14.1f %22.1f\n", names[mode], bench::median(times[mode].cold),
                    bench::median(times[mode].warm), bench::median(times[mode].reads));
    std::printf("%-26s %14.1fx %13.1fx %21.2fx\n", "full scan / page guard",
                bench::median(times[1].cold) / bench::median(times[0].cold),
                bench::median(times[1].warm) / bench::median(times[0].warm),
                bench::median(times[1].reads) / bench::median(times[0].reads));
    std::printf("page guard check, pages cached: %.1f us a read\n", bench::median(perCheck));
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    return runTool("open_bench", argc, argv, run);
}
