#include "commands/dataset_info.h"

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "builder/data_accuracy.h"
#include "commands/input.h"
#include "core/error.h"
#include "store/brick_store.h"

namespace svr::preprocess {

namespace {


nlohmann::json accuracyJson(BrickStore& store, const std::string& sourcePath, const Args& args,
                            std::optional<std::int64_t> builtFrame) {
    // The source read as the dataset was built from it: a build told --kind label reads an
    // int16 file as labels, which the file alone would read as scalars (offset by 32768); the
    // volume of a series it was built from.
    VolumeSourcePtr source = openInput(sourcePath, args, store.volume().kind, builtFrame);
    if (source->info().kind != store.volume().kind)
        throw Error(sourcePath + " is a " + toString(source->info().kind) +
                    " volume but the dataset holds a " + toString(store.volume().kind) +
                    " volume: give --kind " + toString(store.volume().kind) +
                    " or the source it was built from");
    const int stride = int(args.integer("accuracy-stride", 1));
    auto rows = measureAccuracy(store, *source, stride, 0, !args.flag("quiet"));
    const bool label = store.volume().kind == VolumeKind::Label;
    nlohmann::json out = nlohmann::json::array();
    if (label)
        std::fprintf(stderr, "%-6s %-8s %14s %14s %14s\n", "level", "method", "misclassified",
                     "fg lost", "fg gained");
    else
        std::fprintf(stderr, "%-6s %-8s %14s %14s\n", "level", "method", "rmse", "differs");
    for (const auto& r : rows) {
        out.push_back({{"level", r.level}, {"method", toString(r.method)}, {"samples", r.samples},
                       {"rmse", r.rmse}, {"misclassified", r.misclassified},
                       {"foregroundLost", r.foregroundLost}, {"foregroundGained", r.foregroundGained}});
        if (label)
            std::fprintf(stderr, "%-6d %-8s %13.4f%% %13.4f%% %13.4f%%\n", r.level, toString(r.method),
                         100.0 * r.misclassified, 100.0 * r.foregroundLost, 100.0 * r.foregroundGained);
        else
            std::fprintf(stderr, "%-6d %-8s %14.3f %13.2f%%\n", r.level, toString(r.method), r.rmse,
                         100.0 * r.misclassified);
    }
    return out;
}

} // namespace

int datasetInfo(const std::string& dir, const Args& args) {
    StoreOptions options;
    options.shadingNormals = options.nearestApron = false; // the data as stored: no neighbours read
    auto store = BrickStore::open(dir, options);
    const DatasetMetadata& meta = store->metadata();
    nlohmann::json j = meta.toJson();
    j["path"] = dir;
    const std::uint64_t diskBytes = datasetDiskBytes(dir);
    j["directoryBytes"] = diskBytes;
    std::uint64_t sourceBytes = meta.build.value("sourceBytes", std::uint64_t(0));
    if (sourceBytes) j["ratio"] = double(diskBytes) / double(sourceBytes);
    nlohmann::json levels = nlohmann::json::array();
    for (int level = 0; level < meta.geometry.levelCount; ++level) {
        const LevelSummary& s = meta.levels[std::size_t(level)];
        const auto& v = meta.geometry.voxels[std::size_t(level)];
        levels.push_back({{"level", level},
                          {"voxels", {v[0], v[1], v[2]}},
                          {"bricks", s.bricks},
                          {"uniformBricks", s.uniformBricks},
                          {"splitFraction", s.splitFraction},
                          {"storedBytes", {{"split", s.storedBytes[0]}, {"nearest", s.storedBytes[1]},
                                           {"linear", s.storedBytes[2]}}}});
    }
    j["levelSummary"] = levels;
    if (args.flag("accuracy")) {
        std::string source = args.str("source", meta.build.value("source", std::string()));
        if (source.empty())
            throw Error(dir + ": --accuracy needs the original volume (--source FILE)");
        std::optional<std::int64_t> frame;
        if (meta.build.contains("frame") && meta.build["frame"].is_number_integer())
            frame = meta.build["frame"].get<std::int64_t>();
        j["accuracy"] = accuracyJson(*store, source, args, frame);
    }
    if (args.flag("summary")) {
        const VolumeInfo& v = meta.volume;
        std::printf("%s: %lldx%lldx%lld %s %s, %d levels of %d^3 bricks, 3 methods, %.1f MB",
                    dir.c_str(), (long long)v.dims[0], (long long)v.dims[1], (long long)v.dims[2],
                    toString(v.sourceType), toString(v.kind), meta.geometry.levelCount,
                    meta.geometry.brickEdge, double(diskBytes) / 1e6);
        if (sourceBytes) std::printf(" (%.2f of the %.1f MB source)", j["ratio"].get<double>(), double(sourceBytes) / 1e6);
        std::printf("\nsplit voxels per level:");
        for (int level = 1; level < meta.geometry.levelCount; ++level)
            std::printf(" L%d %.1f%%", level, 100.0 * meta.levels[std::size_t(level)].splitFraction);
        std::printf("\n");
        return 0;
    }
    std::cout << j.dump(2) << "\n";
    return 0;
}

} // namespace svr::preprocess
