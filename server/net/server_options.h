// The svr-server command line: parses the options (docs/PROTOCOL.md, README) into ServerOptions,
// with one svr::Error line for anything it cannot use (main prints it and exits 2).
#pragma once

#include <memory>
#include <string>

#include "net/server_context.h"

namespace svr::net {

extern const char* const kServerUsage;

// `environmentToken` is SVR_TOKEN's value (null when unset); --token wins over it.
ServerOptions parseServerOptions(int argc, const char* const* argv, const char* environmentToken);

// "127.0.0.1:8080", "[::1]:0", "localhost:8080" -> address and port; svr::Error otherwise.
void parseListen(const std::string& text, std::string& address, unsigned short& port);

// The renderer --backend asks for. auto: CUDA when this build has it and a GPU answers (its
// brick pool gpuMemoryBytes), else the CPU; `note` then says why the CPU was taken.
std::unique_ptr<Renderer> makeServerRenderer(const ServerOptions& options, std::string& note);

} // namespace svr::net
