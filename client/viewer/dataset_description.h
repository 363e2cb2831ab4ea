// The dataset's description from the HTTP API (GET /api/v1/datasets/NAME: presets, default
// view, extent, LPS directions), fetched with a bounded Beast exchange. The token goes in the
// Authorization header, never in the URL.
#pragma once

#include <chrono>
#include <string>

#include <nlohmann/json.hpp>

#include "client/viewer/client_options.h"

namespace svr::client {

// Throws svr::Error with one line: unreachable, a status with the server's own error line, or
// an answer that is not JSON.
nlohmann::json fetchDatasetDescription(const ServerAddress& server, const std::string& dataset,
                                       const std::string& token, std::chrono::milliseconds timeout);

// The dataset's preset names (`presets`), in the server's order (the first is the default).
std::vector<std::string> presetNames(const nlohmann::json& description);

} // namespace svr::client
