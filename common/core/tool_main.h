// The body of every svr program's main(): run the tool, and turn any exception into one line
// "NAME: message" on stderr and exit code 1 (nothing below main exits).
#pragma once

#include <cstdio>
#include <exception>

namespace svr {

inline int runTool(const char* name, int argc, char** argv, int (*body)(int, char**)) {
    try {
        return body(argc, argv);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", name, e.what());
        return 1;
    }
}

} // namespace svr
