// svr-preprocess info FILE: the header and one streaming pass of statistics, as JSON or a few
// human lines (--summary).
#include <sys/stat.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>

#include "commands/commands.h"
#include "commands/dataset_info.h"
#include "core/args.h"
#include "core/error.h"
#include "readers/layout_source.h"
#include "readers/open_volume.h"
#include "volume/volume_stats.h"

namespace svr::preprocess {
namespace {

const char* kInfoHelp =
    "usage: svr-preprocess info FILE|DATASET_DIR [options]\n"
    "Prints the header and statistics of a volume (raw, NRRD, NIfTI-1), or the metadata and\n"
    "statistics of a built dataset, as JSON. Of a 4-D series: how many volumes it holds, and\n"
    "frame 0's statistics unless --frame N says which.\n"
    "  --summary              a few human lines instead of JSON\n"
    "  --accuracy             dataset: RMSE (scalars) or misclassified voxels (labels) of every\n"
    "                         level and method against the original volume, at level-0 centres\n"
    "  --source FILE          dataset: the original volume (default: the one it was built from)\n"
    "  --accuracy-stride N    dataset: evaluate every N-th voxel along each axis (default 1)\n";

constexpr int kHistogramBins = 32;

std::string number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}

// Smallest stored value with at least `fraction` of the voxels at or below it.
std::uint32_t percentileStored(const VolumeStats& stats, std::uint64_t voxels, double fraction) {
    const double target = fraction * double(voxels);
    double cumulative = 0;
    for (std::size_t v = 0; v < stats.histogram.size(); ++v) {
        cumulative += double(stats.histogram[v]);
        if (cumulative >= target && cumulative > 0) return std::uint32_t(v);
    }
    return stats.maxStored;
}

// Labels present in the data other than 0, which atlases use for background.
std::uint32_t labelsPresent(const VolumeStats& stats) {
    return stats.distinctValues - (stats.histogram.empty() || stats.histogram[0] == 0 ? 0u : 1u);
}

nlohmann::json infoJson(const VoxelLayout& layout, const VolumeInfo& info, const VolumeStats& stats,
                        std::uint64_t sourceBytes) {
    using nlohmann::json;
    const ValueMapping& m = info.mapping;
    json j;
    j["path"] = layout.path;
    j["format"] = layout.format;
    j["encoding"] = toString(layout.encoding);
    if (layout.dataPath != layout.path) j["dataFile"] = layout.dataPath;
    j["name"] = info.name;
    j["dims"] = info.dims;
    j["sourceType"] = toString(layout.type);
    j["byteOrder"] = toString(layout.order);
    j["spacingMm"] = info.spacing;
    j["directions"] = info.directions;
    j["originMm"] = info.origin;
    j["kind"] = toString(info.kind);
    j["storedBits"] = info.storedBits;
    j["mapping"] = {{"slope", m.slope}, {"intercept", m.intercept}};
    j["unit"] = m.unit;
    j["range"] = {{"min", m.toReal(stats.minStored)},
                  {"max", m.toReal(stats.maxStored)},
                  {"minStored", stats.minStored},
                  {"maxStored", stats.maxStored}};
    j["mean"] = m.toReal(stats.mean);
    j["distinctValues"] = stats.distinctValues;
    const auto voxels = std::uint64_t(info.voxelCount());
    const std::vector<std::uint64_t> bins = binHistogram(stats, kHistogramBins);
    const double span = double(stats.maxStored) - double(stats.minStored) + 1.0;
    json edges = json::array();
    for (int b = 0; b <= kHistogramBins; ++b)
        edges.push_back(m.toReal(stats.minStored + span * b / kHistogramBins));
    j["histogram"] = {{"bins", kHistogramBins},
                      {"edges", edges},
                      {"counts", bins},
                      {"p1", m.toReal(percentileStored(stats, voxels, 0.01))},
                      {"p50", m.toReal(percentileStored(stats, voxels, 0.50))},
                      {"p99", m.toReal(percentileStored(stats, voxels, 0.99))}};
    if (layout.frames > 1) {
        j["frames"] = layout.frames; // a 4-D series: the statistics are this frame's
        j["frame"] = layout.frame;
    }
    j["voxels"] = voxels;
    j["voxelMB"] = double(voxels) * (info.storedBits / 8) / 1e6;
    j["sourceMB"] = double(sourceBytes) / 1e6;
    if (info.kind == VolumeKind::Label) {
        j["labelCount"] = labelsPresent(stats);
        json names = json::array();
        for (const LabelInfo& label : info.labels)
            names.push_back({{"value", label.value}, {"name", label.name}, {"rgba", label.rgba}});
        j["labels"] = names;
    }
    return j;
}

std::string summary(const VoxelLayout& layout, const VolumeInfo& info, const VolumeStats& stats) {
    const ValueMapping& m = info.mapping;
    std::string s = info.name + ": " + std::to_string(info.dims[0]) + "x" +
                    std::to_string(info.dims[1]) + "x" + std::to_string(info.dims[2]) + " " +
                    toString(layout.type);
    if (bytesPerVoxel(layout.type) > 1) s += std::string(" ") + toString(layout.order) + "-endian";
    s += ", " + layout.format + (layout.encoding == Encoding::Gzip ? " gzip" : "");
    s += ", spacing " + number(info.spacing[0]) + "x" + number(info.spacing[1]) + "x" +
         number(info.spacing[2]) + " mm, " + toString(info.kind);
    if (layout.frames > 1)
        s += ", frame " + std::to_string(layout.frame) + " of a series of " +
             std::to_string(layout.frames) + " (--frame N for another)";
    if (info.kind == VolumeKind::Scalar) {
        s += ", range " + number(m.toReal(stats.minStored)) + ".." +
             number(m.toReal(stats.maxStored));
        if (!m.unit.empty()) s += " " + m.unit;
        s += "\n";
        return s;
    }
    s += ", values " + std::to_string(stats.minStored) + ".." + std::to_string(stats.maxStored) +
         "\n";
    s += std::to_string(labelsPresent(stats)) + " labels";
    // Every name, wrapped at 100 columns: an atlas's names are what its user looks for.
    std::size_t shown = 0, column = s.size() - s.rfind('\n');
    for (const LabelInfo& label : info.labels) {
        if (label.name.empty()) continue;
        std::string item = std::to_string(label.value) + " " + label.name;
        s += shown++ ? "," : ":";
        if (column + item.size() + 1 > 100) {
            s += "\n ";
            column = 1;
        }
        s += " " + item;
        column += item.size() + 2;
    }
    return s + "\n";
}

bool isDirectory(const std::string& path) {
    struct stat st {};
    return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

} // namespace

int infoCommand(int argc, const char* const* argv) {
    Args args(argc, argv, {"summary", "help", "accuracy", "quiet"});
    if (args.flag("help")) {
        std::cout << kInfoHelp << kOpenOptionsHelp;
        return 0;
    }
    std::set<std::string> known = openOptionNames();
    known.insert({"summary", "help", "accuracy", "quiet", "source", "accuracy-stride"});
    args.allowOnly(known);
    if (args.positionals().size() != 1) throw Error("info needs exactly one FILE (see --help)");
    const std::string path = args.positionals()[0];
    if (isDirectory(path)) return datasetInfo(path, args);
    OpenOptions options = openOptionsFromArgs(args);
    if (!options.frame) options.frame = 0; // a 4-D series: its first volume, and how many it holds
    const VoxelLayout layout = probeVolume(path, options);
    VolumeSourcePtr source = openLayout(layout);
    const VolumeStats stats = computeStats(*source, true);
    if (args.flag("summary"))
        std::cout << summary(layout, source->info(), stats);
    else
        std::cout << infoJson(layout, source->info(), stats, source->sourceBytes()).dump(2) << "\n";
    return 0;
}

} // namespace svr::preprocess
