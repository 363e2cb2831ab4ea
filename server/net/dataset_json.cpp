#include "net/dataset_json.h"

#include "render/patient_view.h"
#include "render/presets.h"
#include "render/renderer.h"
#include "render/view_json.h"

namespace svr::net {

using nlohmann::json;

namespace {

json realRange(const DatasetMetadata& m) {
    const ValueMapping& map = m.volume.mapping;
    double lo = map.toReal(m.minStored), hi = map.toReal(m.maxStored);
    if (lo > hi) std::swap(lo, hi); // a negative slope
    return {{"min", lo}, {"max", hi}, {"unit", map.unit}};
}

} // namespace

json datasetSummary(const std::string& name, const BrickStore& store) {
    const DatasetMetadata& m = store.metadata();
    const VolumeInfo& v = m.volume;
    return {{"name", name},
            {"title", v.name},
            {"kind", toString(v.kind)},
            {"dims", v.dims},
            {"spacing", v.spacing},
            {"levels", m.geometry.levelCount},
            {"valueRange", realRange(m)}};
}

json datasetDescription(const std::string& name, const BrickStore& store) {
    const DatasetMetadata& m = store.metadata();
    const VolumeInfo& v = m.volume;
    json j = datasetSummary(name, store);
    j["origin"] = v.origin;
    j["directions"] = v.directions; // rows: the scanner-frame direction of x, y, z (LPS)
    j["orientation"] = orientationCode(v);
    j["mirrored"] = isMirrored(v);
    j["extent"] = {double(v.dims[0]) * v.spacing[0], double(v.dims[1]) * v.spacing[1],
                   double(v.dims[2]) * v.spacing[2]};
    j["sourceType"] = toString(v.sourceType);
    j["storedBits"] = v.storedBits;
    j["mapping"] = {
        {"slope", v.mapping.slope}, {"intercept", v.mapping.intercept}, {"unit", v.mapping.unit}};
    j["storedRange"] = {m.minStored, m.maxStored};
    if (v.window.known()) j["window"] = {{"min", v.window.lo}, {"max", v.window.hi}};
    // 256 bins over [minStored, maxStored], i.e. over valueRange in real units.
    j["histogram"] = {
        {"min", j["valueRange"]["min"]}, {"max", j["valueRange"]["max"]}, {"counts", m.histogram}};
    json labels = json::array();
    for (const LabelInfo& l : v.labels)
        labels.push_back({{"value", l.value}, {"name", l.name}, {"rgba", l.rgba}});
    j["labels"] = labels;
    json levels = json::array();
    for (int l = 0; l < m.geometry.levelCount; ++l) {
        json level = {{"level", l},
                      {"voxels", m.geometry.voxels[std::size_t(l)]},
                      {"bricks", m.geometry.bricks[std::size_t(l)]}};
        if (std::size_t(l) < m.levels.size()) {
            level["uniformBricks"] = m.levels[std::size_t(l)].uniformBricks;
            level["splitFraction"] = m.levels[std::size_t(l)].splitFraction;
        }
        levels.push_back(level);
    }
    j["brickEdge"] = m.geometry.brickEdge;
    j["levelInfo"] = levels;
    j["presets"] = fittingPresets(v);
    // The presets' curves, so a viewer can draw and edit them (the names alone say nothing).
    json curves = json::object();
    for (const std::string& preset : fittingPresets(v)) {
        // In real units: relative presets span this dataset's display window.
        TransferFunctionSpec spec = absoluteSpec(presetTransferFunction(preset), v,
                                                 std::uint16_t(m.minStored), std::uint16_t(m.maxStored));
        spec.preset.clear(); // the curves themselves, not the name again
        curves[preset] = transferFunctionToJson(spec);
    }
    j["transferFunctions"] = curves;
    j["defaultView"] = viewToJson(defaultView(v));
    return j;
}

} // namespace svr::net
