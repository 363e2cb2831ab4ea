// Transfer-function presets, shipped as JSON files in common/render/presets/ and embedded in
// the library at build time: ct-bone, ct-soft-tissue, ct-spike (impulsive), mri, labels.
#pragma once

#include <string>
#include <vector>

#include "render/transfer_function.h"

namespace svr {

std::vector<std::string> presetNames();
// The preset as a spec (with `preset` set to its name); svr::Error for an unknown name.
TransferFunctionSpec presetTransferFunction(const std::string& name);

} // namespace svr
