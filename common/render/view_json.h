// The view JSON the server, the clients and svr-render speak (docs/PROTOCOL.md, "View"):
// strict parsing into View (every nlohmann::json exception caught, non-finite numbers,
// out-of-range integers, degenerate cameras, oversized transfer functions and images rejected
// with one-line svr::Error messages) and the reverse.
#pragma once

#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "render/renderer.h"

namespace svr {

// Fields absent from `j` keep their value from `defaults`. `what` names the source in errors
// ("view.json", "message"). Top-level keys not in the view format are rejected unless listed
// in `extraKeys` (so the server can add "format", "quality", ... of its own).
View parseView(const nlohmann::json& j, const View& defaults, const std::string& what,
               const std::set<std::string>& extraKeys = {});
// Parses text first; malformed JSON is an svr::Error naming `what`.
View parseViewText(const std::string& text, const View& defaults, const std::string& what,
                   const std::set<std::string>& extraKeys = {});
// A transfer function in any accepted form: a preset name, {"preset"}, {"points"},
// {"colors", "opacities"}, a ParaView colour map object {"RGBPoints", "Points"} or a ParaView
// colour-map file (an array holding one such object).
TransferFunctionSpec parseTransferFunction(const nlohmann::json& j, const std::string& what);

nlohmann::json viewToJson(const View& view);
nlohmann::json transferFunctionToJson(const TransferFunctionSpec& spec);

} // namespace svr
