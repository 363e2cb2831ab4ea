// svr-preprocess build INPUT -o DATASET_DIR: the split-voxel octree database of a volume.
#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <filesystem>

#include "builder/octree_builder.h"
#include "commands/commands.h"
#include "commands/input.h"
#include "core/args.h"
#include "core/error.h"
#include "readers/open_volume.h"

namespace svr::preprocess {

namespace {

const char* kBuildHelp =
    "usage: svr-preprocess build INPUT -o DATASET_DIR [options]\n"
    "  INPUT                 a .nrrd/.nhdr/.nii/.nii.gz/raw file, or phantom:NAME:WxHxD[:SEED]\n"
    "  -o, --output DIR      the dataset directory to create (atomically)\n"
    "  --threshold T         split separation threshold in stored units (default 10 for 8-bit,\n"
    "                        10/255 of the value range for 16-bit)\n"
    "  --brick N             brick edge in voxels, a power of two (default 32)\n"
    "  --memory-limit MB     refuse to build when the pipeline would need more (default 0: none)\n"
    "  --threads N           worker threads (default: one per core)\n"
    "  --overwrite           replace an existing dataset (only once the new one is complete)\n"
    "  --quiet               no progress bar\n"
    "  --timings             also print where the build's time went, per thread\n"
    "Input options (raw files, kind and unit overrides):\n";

// Decimal units (MB = 10^6 bytes), as the MB/s figure is.
std::string humanBytes(std::uint64_t bytes) {
    char text[64];
    if (bytes >= 1000000000ull) std::snprintf(text, sizeof text, "%.2f GB", double(bytes) / 1e9);
    else if (bytes >= 1000000ull) std::snprintf(text, sizeof text, "%.1f MB", double(bytes) / 1e6);
    else std::snprintf(text, sizeof text, "%.1f KB", double(bytes) / 1e3);
    return text;
}

} // namespace

int buildCommand(int argc, const char* const* argv) {
    // "-o" is accepted as a synonym of --output.
    std::vector<const char*> args(argv, argv + argc);
    for (auto& a : args)
        if (!std::strcmp(a, "-o")) a = "--output";
    Args parsed(int(args.size()), args.data(), {"overwrite", "quiet", "timings", "help"});
    if (parsed.flag("help")) {
        std::fputs(kBuildHelp, stdout);
        std::fputs(kOpenOptionsHelp, stdout);
        return 0;
    }
    std::set<std::string> known = {"output", "threshold", "brick", "memory-limit", "threads",
                                   "overwrite", "quiet", "timings", "help"};
    for (const auto& option : inputOptionNames()) known.insert(option);
    parsed.allowOnly(known);
    if (parsed.positionals().size() != 1) throw Error(std::string("expected one INPUT\n") + kBuildHelp);
    const std::string input = parsed.positionals()[0];
    const std::string output = parsed.required("output");

    BuildOptions options;
    if (parsed.has("kind")) options.kind = parseVolumeKind(parsed.str("kind", ""));
    if (parsed.has("threshold")) options.threshold = float(parsed.number("threshold", 10));
    options.brickEdge = int(parsed.integer("brick", 32));
    options.memoryLimitMB = parsed.integer("memory-limit", 0);
    if (options.memoryLimitMB < 0) throw Error("--memory-limit must be 0 (none) or a number of MB");
    std::int64_t threads = parsed.integer("threads", 0);
    if (threads < 0 || threads > 256) throw Error("--threads must be between 0 (one per core) and 256");
    options.threads = unsigned(threads);
    options.overwrite = parsed.flag("overwrite");
    options.showProgress = !parsed.flag("quiet");
    options.sourceName = input;
    if (parsed.has("frame")) options.frame = parsed.integer("frame", 0);

    // The builder allocates and frees slices and bricks of a few hundred KB all the time; with
    // glibc's defaults freed memory went back to the kernel and every reuse faulted its pages in
    // again (measured: 39 k page faults, 2.30 s; kept: 29 k, 2.18 s on the CT phantom).
    mallopt(M_MMAP_THRESHOLD, 256 << 20);
    mallopt(M_TRIM_THRESHOLD, 1 << 30);
    VolumeSourcePtr source = openInput(input, parsed);
    // Like mkdir -p for the folder that will hold the dataset; the dataset itself is atomic.
    std::filesystem::path parent = std::filesystem::absolute(output).parent_path();
    std::error_code ec;
    std::filesystem::create_directories(parent, ec);
    if (ec) throw Error(parent.string() + ": cannot create the folder: " + ec.message());
    BuildReport r = buildDataset(*source, output, options);

    const double mb = double(r.sourceBytes) / 1e6;
    std::printf("built %s: %lldx%lldx%lld %s %s, %d levels\n", output.c_str(),
                (long long)r.metadata.volume.dims[0], (long long)r.metadata.volume.dims[1],
                (long long)r.metadata.volume.dims[2], toString(r.metadata.volume.sourceType),
                toString(r.metadata.volume.kind), r.metadata.geometry.levelCount);
    std::printf("source %s, database %s (ratio %.3f), split voxels %.1f%%, %.2f s, %.1f MB/s, "
                "peak memory %s (estimate %s), commit %.2f s\n",
                humanBytes(r.sourceBytes).c_str(), humanBytes(r.directoryBytes).c_str(),
                r.sourceBytes ? double(r.directoryBytes) / double(r.sourceBytes) : 0.0, r.splitPercent,
                r.seconds, r.seconds > 0 ? mb / r.seconds : 0.0, humanBytes(r.peakMemoryBytes).c_str(),
                humanBytes(r.estimatedMemoryBytes).c_str(), r.commitSeconds);
    if (parsed.flag("timings")) {
        const BuildTimings& t = r.timings;
        std::printf("timings (s): reader busy %.2f; pipeline waits for it %.2f, makes child slices "
                    "%.2f, runs row jobs %.2f, waits for the last rows %.2f; row writer runs row jobs "
                    "%.2f; storing records %.2f; commit %.2f; %u threads\n",
                    t.readerBusy, t.readerWait, t.childSlices, t.rowsOnPipeline, t.finish,
                    t.rowsOnWriter, t.stores, r.commitSeconds,
                    unsigned(r.metadata.build.value("threads", 0)));
    }
    return 0;
}

} // namespace svr::preprocess
