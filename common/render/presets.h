// Transfer-function presets, shipped as JSON files in common/render/presets/ and embedded in
// the library at build time: ct-bone, ct-soft-tissue, ct-lung, ct-spike (impulsive), auto, mri,
// labels.
#pragma once

#include <string>
#include <vector>

#include "render/transfer_function.h"
#include "volume/volume_info.h"

namespace svr {

std::vector<std::string> presetNames();
// The preset as a spec (with `preset` set to its name); svr::Error for an unknown name.
TransferFunctionSpec presetTransferFunction(const std::string& name);

// The presets that suit a volume, its default first: "labels" for label volumes; "ct-bone",
// "ct-soft-tissue", "ct-lung", "ct-spike" for Hounsfield units; "auto", "mri" for other
// scalar data (both span its display window, value_window.h).
std::vector<std::string> fittingPresets(const VolumeInfo& volume);

} // namespace svr
