#include "commands/commands.h"
#include "core/error.h"

namespace svr::preprocess {

int infoCommand(int, const char* const*) { throw Error("'info' is not built yet"); }

} // namespace svr::preprocess
