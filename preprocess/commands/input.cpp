#include "commands/input.h"

#include "phantoms/phantom.h"
#include "readers/open_volume.h"

namespace svr::preprocess {

VolumeSourcePtr openInput(const std::string& input, const Args& args) {
    if (isPhantomSpec(input)) return makePhantomFromSpec(input);
    return openVolume(input, openOptionsFromArgs(args));
}

const std::set<std::string>& inputOptionNames() { return openOptionNames(); }

} // namespace svr::preprocess
