// `svr-loadtest make-path`: writes a camera path (client/paths/) for a dataset known by its
// description (a file, or GET /api/v1/datasets/NAME of a running server) or by its grid alone
// (--dims, --spacing: the server's default view is computed the same way).
#pragma once

namespace svr::loadtest {

// argv[0] is "make-path". Returns the exit code (2 for bad options).
int makePathCommand(int argc, char** argv);

} // namespace svr::loadtest
