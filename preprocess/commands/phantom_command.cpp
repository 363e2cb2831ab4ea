#include "commands/commands.h"
#include "core/error.h"

namespace svr::preprocess {

int phantomCommand(int, const char* const*) { throw Error("'phantom' is not built yet"); }

} // namespace svr::preprocess
