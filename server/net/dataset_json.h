// What the HTTP API says about a dataset: a one-line summary for the list and the full
// description (grid, orientation, value range in real units, histogram, labels, levels, the
// presets that suit it and the default view), both as JSON built from its metadata.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "store/brick_store.h"

namespace svr::net {

nlohmann::json datasetSummary(const std::string& name, const BrickStore& store);
nlohmann::json datasetDescription(const std::string& name, const BrickStore& store);

} // namespace svr::net
