// svr-preprocess: turns volumes into split-voxel octree databases.
#include <cstdio>
#include <cstring>
#include <exception>

#include "commands/commands.h"
#include "core/error.h"

namespace {

const char* kUsage =
    "usage: svr-preprocess COMMAND ...\n"
    "  info FILE|DATASET_DIR [--raw-dims WxHxD --raw-type T ...]   header and statistics as JSON\n"
    "  phantom NAME --size WxHxD -o FILE.nrrd                       write a generated phantom\n"
    "  build INPUT -o DATASET_DIR                                   build the octree database\n"
    "  verify DATASET_DIR                                           check every page and brick\n"
    "Run 'svr-preprocess COMMAND --help' for the options of one command.\n";

} // namespace

int main(int argc, char** argv) {
    using namespace svr::preprocess;
    if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
        std::fputs(kUsage, argc < 2 ? stderr : stdout);
        return argc < 2 ? 2 : 0;
    }
    const char* command = argv[1];
    try {
        if (!std::strcmp(command, "info")) return infoCommand(argc - 1, argv + 1);
        if (!std::strcmp(command, "phantom")) return phantomCommand(argc - 1, argv + 1);
        if (!std::strcmp(command, "build")) return buildCommand(argc - 1, argv + 1);
        if (!std::strcmp(command, "verify")) return verifyCommand(argc - 1, argv + 1);
        std::fprintf(stderr, "svr-preprocess: unknown command '%s'\n%s", command, kUsage);
        return 2;
    } catch (const svr::Error& e) {
        std::fprintf(stderr, "svr-preprocess %s: error: %s\n", command, e.what());
        return 1;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "svr-preprocess %s: error: out of memory (try --memory-limit)\n", command);
        return 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-preprocess %s: internal error: %s\n", command, e.what());
        return 1;
    }
}
