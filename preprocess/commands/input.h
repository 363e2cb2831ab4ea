// What a subcommand reads: a volume file (with the shared --raw-* / --kind / --unit options)
// or a phantom spec "phantom:NAME:WxHxD[:SEED]", so data can be made where it is used.
#pragma once

#include <optional>
#include <set>
#include <string>

#include "core/args.h"
#include "volume/volume_source.h"

namespace svr::preprocess {

// kindIfUnsaid: the kind to read a file as when --kind is not given (instead of its header's);
// frameIfUnsaid: the volume of a series to read when --frame is not given.
VolumeSourcePtr openInput(const std::string& input, const Args& args,
                          std::optional<VolumeKind> kindIfUnsaid = std::nullopt,
                          std::optional<std::int64_t> frameIfUnsaid = std::nullopt);
const std::set<std::string>& inputOptionNames();

} // namespace svr::preprocess
