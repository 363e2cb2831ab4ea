// `svr-preprocess info DATASET_DIR [--accuracy --source FILE]`: a built dataset's metadata and
// statistics as JSON, and optionally its accuracy in data space against the original volume.
#pragma once

#include <string>

#include "core/args.h"

namespace svr::preprocess {

int datasetInfo(const std::string& dir, const Args& args);

} // namespace svr::preprocess
