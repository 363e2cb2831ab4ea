// Window mode: SDL's event loop on the main thread, wiring the stream connection (network
// thread), the frame decoder (its own thread), the camera controls, the keys and the status
// bar. Exits on q, Esc or closing the window; with --screenshot --exit-after-screenshot once
// the first final frame of the window's size is on screen and written.
#pragma once

#include "client/viewer/client_options.h"

namespace svr::client {

// The exit code: 0, or 1 for a runtime failure (no window, refused, no final frame in time for
// --exit-after-screenshot).
int runViewer(const ClientOptions& options);

} // namespace svr::client
