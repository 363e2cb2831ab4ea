// svr-client: a window showing svr-server's stream (SDL2), or with --headless a replay of a
// camera path that writes the frames and a stats summary. Exit codes: 0 ok, 1 runtime failure,
// 2 bad options.
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <exception>

#include "client/viewer/client_options.h"
#include "client/viewer/headless_replay.h"
#include "client/viewer/viewer_app.h"
#include "client/viewer/viewer_state.h"

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN); // a closed socket or stdout is an error code, not a death
    svr::client::ClientOptions options;
    try {
        options = svr::client::parseClientOptions(argc, argv, std::getenv("SVR_TOKEN"));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-client: %s\n", e.what());
        return 2;
    }
    if (options.help) {
        std::fputs(svr::client::kClientUsage, stdout);
        std::fputs("\nkeys in the window:\n", stdout);
        std::fputs(svr::client::kKeyHelp, stdout);
        return 0;
    }
    try {
        return options.headless ? svr::client::runHeadless(options)
                                : svr::client::runViewer(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-client: %s\n", e.what());
        return 1;
    }
}
