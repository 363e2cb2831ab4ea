// svr-preprocess phantom NAME --size WxHxD -o FILE.nrrd: writes a generated phantom (SPEC §3) as
// NRRD, streamed slab by slab, and prints one summary line.
#include <sys/stat.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "commands/commands.h"
#include "core/args.h"
#include "core/error.h"
#include "phantoms/phantom.h"
#include "readers/nrrd_writer.h"

namespace svr::preprocess {
namespace {

const char* kPhantomHelp =
    "usage: svr-preprocess phantom NAME --size WxHxD -o FILE.nrrd [options]\n"
    "Writes a generated volume as NRRD. NAME is one of:\n"
    "  ct       CT-like head, 8-bit, HU = 16 * value - 1024, partial volume and noise\n"
    "  labels   label scene of voxelised solids (the source's \"statues\"; alias statues)\n"
    "  sheets   one-voxel sheets, tubes and rods, axis-aligned and oblique\n"
    "  shells   nested spherical shells with distinct values (spike transfer functions)\n"
    "Options:\n"
    "  --size WxHxD           grid in voxels (required)\n"
    "  -o, --output FILE      FILE.nrrd (attached) or FILE.nhdr (voxels in FILE.raw[.gz])\n"
    "  --seed N               noise seed, default 1 (only ct has noise)\n"
    "  --gzip                 gzip-encode the voxels\n"
    "  --gzip-level N         1 (fast) .. 9 (small), default 6\n"
    "The builder also takes the phantom directly: svr-preprocess build phantom:ct:512x512x400 "
    "...\n";

bool endsWith(const std::string& s, const std::string& suffix) {
    return s.size() >= suffix.size() &&
           s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

std::uint64_t fileBytes(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 ? std::uint64_t(st.st_size) : 0;
}

} // namespace

int phantomCommand(int argc, const char* const* argv) {
    // "-o" is accepted as a synonym of --output.
    std::vector<const char*> args(argv, argv + argc);
    for (auto& a : args)
        if (!std::strcmp(a, "-o")) a = "--output";
    Args parsed(int(args.size()), args.data(), {"help", "gzip"});
    if (parsed.flag("help")) {
        std::fputs(kPhantomHelp, stdout);
        return 0;
    }
    parsed.allowOnly({"help", "size", "output", "seed", "gzip", "gzip-level"});
    if (parsed.positionals().size() != 1)
        throw Error("phantom: give exactly one NAME (ct, labels, sheets, shells); see --help");
    const std::string name = parsed.positionals()[0];
    const std::string output = parsed.required("output");
    auto dims = parseIntList(parsed.required("size"), 3, "--size");
    const std::int64_t seed = parsed.integer("seed", 1);
    if (seed < 0) throw Error("--seed must be 0 or more");
    NrrdWriteOptions options;
    options.gzip = parsed.flag("gzip");
    options.gzipLevel = int(parsed.integer("gzip-level", 6));
    if (options.gzipLevel < 1 || options.gzipLevel > 9) throw Error("--gzip-level must be 1..9");
    options.showProgress = true;
    if (endsWith(output, ".nhdr")) {
        options.detached = true;
    } else if (!endsWith(output, ".nrrd")) {
        throw fileError(output, "the output must end in .nrrd (attached) or .nhdr (detached)");
    }

    PhantomPtr phantom = createPhantom(name, {dims[0], dims[1], dims[2]}, std::uint64_t(seed));
    auto start = std::chrono::steady_clock::now();
    writeNrrd(*phantom, output, options);
    double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    std::uint64_t bytes = fileBytes(output);
    if (options.detached) bytes += fileBytes(detachedDataPath(output, options.gzip));
    const VolumeInfo& info = phantom->info();
    const double sourceMb = double(phantom->sourceBytes()) / 1e6;
    std::printf("wrote %s: phantom %s (seed %lld) %lldx%lldx%lld %s %s, %.1f MB file, %.2f s, "
                "%.1f MB/s\n",
                output.c_str(), phantom->kindName().c_str(), (long long)seed,
                (long long)info.dims[0], (long long)info.dims[1], (long long)info.dims[2],
                toString(info.kind), info.storedBits == 8 ? "uint8" : "uint16", double(bytes) / 1e6,
                seconds, seconds > 0 ? sourceMb / seconds : 0.0);
    return 0;
}

} // namespace svr::preprocess
