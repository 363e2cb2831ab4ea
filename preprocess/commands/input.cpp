#include "commands/input.h"

#include "core/error.h"
#include "phantoms/phantom.h"
#include "readers/open_volume.h"

namespace svr::preprocess {

VolumeSourcePtr openInput(const std::string& input, const Args& args,
                          std::optional<VolumeKind> kindIfUnsaid,
                          std::optional<std::int64_t> frameIfUnsaid) {
    if (isPhantomSpec(input)) {
        // A phantom is made, not read: the options that say how to read a file would be lost.
        for (const std::string& option : openOptionNames())
            if (option != "kind" && args.has(option))
                throw Error("--" + option + " applies to volume files, not to a phantom (" +
                            input + ")");
        return makePhantomFromSpec(input);
    }
    OpenOptions options = openOptionsFromArgs(args);
    if (!options.kind) options.kind = kindIfUnsaid;
    if (!options.frame) options.frame = frameIfUnsaid;
    return openVolume(input, options);
}

const std::set<std::string>& inputOptionNames() { return openOptionNames(); }

} // namespace svr::preprocess
