// svr-preprocess verify DATASET_DIR: checks a dataset (a copy on a new node, say) before it is
// served: Berkeley DB's verify, the metadata, and every brick read back through its checksums
// (store/dataset_verify.h). Exit 0 when whole, 1 with what is broken.
#include <cstdio>
#include <memory>
#include <string>

#include "commands/commands.h"
#include "core/args.h"
#include "core/error.h"
#include "core/progress.h"
#include "store/dataset_verify.h"

namespace svr::preprocess {
namespace {

const char* kVerifyHelp =
    "usage: svr-preprocess verify DATASET_DIR [--threads N] [--quiet]\n"
    "Checks a built dataset: Berkeley DB's verify of bricks.db (structure, page checksums),\n"
    "the metadata (format version, checksum), and every brick of every method and level read\n"
    "and decoded through its checksums. Prints one line per problem and a summary; exits 0\n"
    "when the dataset is whole, 1 when anything is broken (copy it again, or rebuild it).\n"
    "  --threads N   reader threads (default: one per hardware thread)\n"
    "  --quiet       no progress bar and no summary (the exit code says it)\n";

} // namespace

int verifyCommand(int argc, const char* const* argv) {
    Args args(argc, argv, {"help", "quiet"});
    if (args.flag("help")) {
        std::fputs(kVerifyHelp, stdout);
        return 0;
    }
    args.allowOnly({"help", "quiet", "threads"});
    if (args.positionals().size() != 1)
        throw Error("verify: give one DATASET_DIR (a folder svr-preprocess build wrote); see --help");
    const std::string dir = args.positionals()[0];
    const std::int64_t threads = args.integer("threads", 0);
    if (threads < 0 || threads > 256) throw Error("--threads must be 0..256");
    const bool quiet = args.flag("quiet");
    std::unique_ptr<ProgressBar> bar;
    const VerifyReport r = verifyDataset(dir, unsigned(threads), [&](std::int64_t done, std::int64_t total) {
        if (quiet) return;
        if (!bar && ProgressBar::enabled()) bar = std::make_unique<ProgressBar>("verify", std::uint64_t(total), "bricks");
        if (bar) bar->set(std::uint64_t(done));
    });
    if (bar) bar->finish();
    if (!r.databaseProblem.empty())
        std::fprintf(stderr, "verify %s: the database: %s\n", dir.c_str(), r.databaseProblem.c_str());
    if (!r.metadataProblem.empty())
        std::fprintf(stderr, "verify %s: cannot open the dataset: %s\n", dir.c_str(), r.metadataProblem.c_str());
    for (const auto& b : r.broken)
        std::fprintf(stderr, "verify %s: brick %s: %s\n", dir.c_str(), b.brick.c_str(), b.problem.c_str());
    if (r.brokenCount > std::int64_t(r.broken.size()))
        std::fprintf(stderr, "verify %s: ... and %lld more broken bricks\n", dir.c_str(),
                     (long long)(r.brokenCount - std::int64_t(r.broken.size())));
    if (!quiet)
        std::printf("%s %s: %lld bricks (%lld uniform), %lld read back whole (%.1f MB decoded), "
                    "%lld broken; Berkeley DB verify %s\n",
                    r.ok() ? "verified" : "BROKEN", dir.c_str(), (long long)r.bricks,
                    (long long)r.uniformBricks, (long long)r.checked, double(r.payloadBytes) / 1e6,
                    (long long)r.brokenCount, r.databaseProblem.empty() ? "ok" : "FAILED");
    return r.ok() ? 0 : 1;
}

} // namespace svr::preprocess
