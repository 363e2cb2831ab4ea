// The svr-server command line: parses the options (docs/PROTOCOL.md, README) into ServerOptions,
// with one svr::Error line for anything it cannot use (main prints it and exits 2).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "net/server_context.h"

namespace svr::net {

extern const char* const kServerUsage;

// `environmentToken` is SVR_TOKEN's value (null when unset); --token wins over it.
ServerOptions parseServerOptions(int argc, const char* const* argv, const char* environmentToken);

// "127.0.0.1:8080", "[::1]:0", "localhost:8080" -> address and port; svr::Error otherwise.
void parseListen(const std::string& text, std::string& address, unsigned short& port);

// --gpus: "all" (every device), a count N (devices 0..N-1) or a list "0,1" / "0,0" (a device
// named twice gets two workers; "1," is device 1 alone), checked against `deviceCount` (< 0:
// the form only, and "all" gives no devices).
std::vector<int> parseGpus(const std::string& text, int deviceCount);

// The render workers' renderers --backend asks for. auto: CUDA when this build has it and the
// GPUs answer (one per --gpus entry, each with a brick pool of gpuMemoryBytes), else --workers
// CPU renderers; `note` then says why the CPU was taken.
std::vector<WorkerRenderer> makeServerRenderers(const ServerOptions& options, std::string& note);

} // namespace svr::net
