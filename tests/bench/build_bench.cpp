// Dataset build throughput (issue 3): streams the input once as the baseline (what reading or
// generating the source costs alone), then builds the dataset `--runs` times and prints each
// run, the median and the ratio to the baseline. MB are 10^6 bytes of source voxels, as
// `svr-preprocess build` counts them. Each run is a fresh process of svr-preprocess when
// --tool gives its path (page faults and all, as a user sees it); in-process otherwise. Usage:
//   build_bench [INPUT] [--runs 5] [--threads N] [--work DIR] [--tool PATH] [input options]
// INPUT defaults to phantom:ct:512x512x400, the benchmark volume.
#include <sys/resource.h>

#include <chrono>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "bench_stats.h"
#include "builder/octree_builder.h"
#include "commands/input.h"
#include "core/args.h"
#include "core/error.h"
#include "core/tool_main.h"
#include "store/brick_store.h"

namespace {

using namespace svr;
namespace fs = std::filesystem;

double seconds(std::chrono::steady_clock::time_point since) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - since).count();
}

double cpuSeconds(int who = RUSAGE_SELF) {
    struct rusage u {};
    getrusage(who, &u);
    return double(u.ru_utime.tv_sec + u.ru_stime.tv_sec) + 1e-6 * double(u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

int run(int argc, char** argv) {
    Args args(argc, argv, {});
    std::set<std::string> known = {"runs", "threads", "work", "tool"};
    for (const auto& option : preprocess::inputOptionNames()) known.insert(option);
    args.allowOnly(known);
    const std::string input = args.positionals().empty() ? "phantom:ct:512x512x400" : args.positionals()[0];
    const int runs = int(args.integer("runs", 5));
    const unsigned threads = unsigned(args.integer("threads", 0));
    const fs::path work = args.str("work", (fs::temp_directory_path() / "svr-build-bench").string());
    if (runs < 1) throw Error("--runs must be at least 1");
    const std::string tool = args.str("tool", "");
    fs::create_directories(work);
    const std::string dir = (work / "dataset").string();

    VolumeSourcePtr source = preprocess::openInput(input, args);
    const VolumeInfo info = source->info();
    const double mb = double(info.voxelCount()) * double(bytesPerVoxel(info.sourceType)) / 1e6;

    // Baseline: the source streamed slice by slice, as the builder's reader does.
    std::vector<std::uint16_t> slice(std::size_t(info.sliceVoxels()));
    auto t0 = std::chrono::steady_clock::now();
    source->rewind();
    for (std::int64_t z = 0; z < info.dims[2]; ++z) source->readSlices(z, 1, slice.data());
    const double readSeconds = seconds(t0);

    std::printf("build_bench: %s, %lldx%lldx%lld, %.1f MB of source, threads %s, %s\n", input.c_str(),
                (long long)info.dims[0], (long long)info.dims[1], (long long)info.dims[2], mb,
                threads ? std::to_string(threads).c_str() : "one per core",
                tool.empty() ? "in-process builds" : ("a fresh " + tool + " per run").c_str());
    std::printf("%-10s %9s %9s %9s %9s %10s %10s\n", "run", "wall s", "MB/s", "CPU s", "commit s",
                "peak MB", "dataset MB"); // MB = 10^6 bytes
    std::printf("%-10s %9.3f %9.1f %9s %9s %10s %10s\n", "read only", readSeconds, mb / readSeconds,
                "", "", "", "");
    std::vector<double> walls;
    auto row = [&](int run, double wall, double cpu, double commit, double peakMB, double datasetMB) {
        walls.push_back(wall);
        std::printf("%-10d %9.3f %9.1f %9.2f %9.3f %10.0f %10.1f\n", run, wall, mb / wall, cpu,
                    commit, peakMB, datasetMB);
    };
    for (int r = 0; r < runs; ++r) {
        fs::remove_all(dir);
        if (!tool.empty()) { // a fresh process, as a user runs it
            std::string command = "'" + tool + "' build '" + input + "' -o '" + dir + "' --quiet";
            if (threads) command += " --threads " + std::to_string(threads);
            const double cpu0 = cpuSeconds(RUSAGE_CHILDREN);
            auto start = std::chrono::steady_clock::now();
            FILE* pipe = popen(command.c_str(), "r");
            if (!pipe) throw Error("cannot run " + tool);
            std::string out;
            char buffer[512];
            while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
            const int status = pclose(pipe);
            const double wall = seconds(start), cpu = cpuSeconds(RUSAGE_CHILDREN) - cpu0;
            if (status != 0) throw Error(tool + " failed:\n" + out);
            double commit = 0, peak = 0;
            const auto at = out.find("commit ");
            if (at != std::string::npos) commit = std::atof(out.c_str() + at + 7);
            const auto pk = out.find("peak memory ");
            if (pk != std::string::npos) peak = std::atof(out.c_str() + pk + 12);
            row(r + 1, wall, cpu, commit, peak, double(datasetDiskBytes(dir)) / 1e6);
            continue;
        }
        BuildOptions options;
        options.threads = threads;
        options.showProgress = false;
        options.sourceName = input;
        const double cpu0 = cpuSeconds();
        BuildReport report = buildDataset(*source, dir, options);
        const double cpu = cpuSeconds() - cpu0;
        row(r + 1, report.seconds, cpu, report.commitSeconds, double(report.peakMemoryBytes) / 1e6,
            double(report.directoryBytes) / 1e6);
    }
    const double median = bench::median(walls);
    std::printf("%-10s %9.3f %9.1f   (%.1fx the read-only time)\n", "median", median, mb / median,
                median / readSeconds);
    fs::remove_all(dir);
    return 0;
}

} // namespace

int main(int argc, char** argv) { return runTool("build_bench", argc, argv, run); }
