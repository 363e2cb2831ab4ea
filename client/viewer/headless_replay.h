// svr-client --headless: replays a camera path (client/core/camera_path.h) in real time over the
// stream without a window (no DISPLAY needed), writes every frame it receives to
// DIR/frame-NNNNNN.jpg|png and DIR/stats.json, and prints a summary table.
#pragma once

#include "client/viewer/client_options.h"

namespace svr::client {

// 0: the path was replayed and its last input got a final frame, with no errors; 1: a runtime
// failure (server unreachable or gone, no final frame within --timeout, the server's errors),
// stats.json written as far as it got; 2: a bad path file or --out (the line names the step).
int runHeadless(const ClientOptions& options);

} // namespace svr::client
