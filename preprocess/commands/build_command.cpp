#include "commands/commands.h"
#include "core/error.h"

namespace svr::preprocess {

int buildCommand(int, const char* const*) { throw Error("'build' is not built yet"); }

} // namespace svr::preprocess
