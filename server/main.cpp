// svr-server: serves every dataset under --data over HTTP (/api/v1) and the WebSocket stream
// (docs/PROTOCOL.md). This file only wires the parts together and runs the shutdown sequence.
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <future>
#include <thread>
#include <vector>

#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/signal_set.hpp>

#include "core/error.h"
#include "net/http_api.h"
#include "net/listener.h"
#include "net/server_options.h"
#include "net/websocket_session.h"

namespace net = boost::asio;
using namespace svr::net;

namespace {

// SIGTERM to exit within 2 s: this long for answers and streams to finish, then the renders
// are cancelled, and the last answers (503 for a cancelled frame) have until kAnswerLimit.
constexpr std::chrono::milliseconds kGrace{1200};
constexpr std::chrono::milliseconds kAnswerLimit{1700};

// ADDRESS:PORT, the address bracketed when it is IPv6.
std::string hostPort(const net::ip::tcp::endpoint& endpoint) {
    const auto address = endpoint.address();
    const std::string host =
        address.is_v6() ? "[" + address.to_string() + "]" : address.to_string();
    return host + ":" + std::to_string(endpoint.port());
}

std::string urlOf(const net::ip::tcp::endpoint& endpoint) {
    return "http://" + hostPort(endpoint) + "/";
}

int serve(const ServerOptions& options) {
    // Startup: anything wrong here is the options' fault (exit 2).
    std::string note;
    ServerContext context(options, makeServerRenderers(options, note));
    if (!note.empty()) std::fprintf(stderr, "svr-server: %s\n", note.c_str());
    HttpApi api(context);
    net::io_context ioc(int(options.ioThreads));
    boost::system::error_code ec;
    const auto address = net::ip::make_address(options.listenAddress, ec);
    if (ec) throw svr::Error("--listen: '" + options.listenAddress + "' is not an IP address");
    auto listener = std::make_shared<Listener>(ioc, net::ip::tcp::endpoint(address, options.port),
                                               context, api);
    std::promise<void> stopRequested;
    // Before the first line is printed: whoever reads it may signal at once.
    net::signal_set signals(ioc, SIGINT, SIGTERM);
    signals.async_wait([&](boost::system::error_code error, int) {
        if (error) return;
        listener->stop();
        api.stop();
        closeAllStreams(context);
        stopRequested.set_value();
    });
    const std::string url = urlOf(listener->localEndpoint());
    if (context.name.empty()) context.name = hostPort(listener->localEndpoint());
    std::string workers;
    for (std::size_t i = 0; i < context.workers.size(); ++i)
        workers += (i ? ", " : "") + context.workers[i].name;
    std::printf("svr-server listening on %s\n", url.c_str());
    std::printf("backend %s (%zu render worker%s: %s), %zu datasets under %s%s\n",
                context.workers.backend(), context.workers.size(),
                context.workers.size() == 1 ? "" : "s", workers.c_str(),
                context.registry.names().size(), options.dataDir.c_str(),
                options.token.empty() ? "" : ", token required");
    std::printf("open %s in a browser%s\n", url.c_str(),
                options.webDir.empty() ? " (no --web DIR: the API only)" : "");
    std::fflush(stdout);

    auto work = net::make_work_guard(ioc); // answers posted by render workers still run
    listener->run();
    std::vector<std::thread> threads;
    for (unsigned i = 0; i < options.ioThreads; ++i)
        threads.emplace_back([&ioc] { ioc.run(); });

    stopRequested.get_future().wait();
    const auto start = std::chrono::steady_clock::now();
    auto waitFor = [](std::chrono::steady_clock::time_point deadline, auto busy) {
        while (std::chrono::steady_clock::now() < deadline && busy())
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
    };
    waitFor(start + kGrace,
            [&] { return api.answering.load() > 0 || context.streamSessions.load() > 0; });
    api.cancelRenders();
    context.workers.shutdown(); // queued jobs answered as cancelled, running ones end early
    waitFor(start + kAnswerLimit, [&] { return api.answering.load() > 0; }); // those answers
    work.reset();
    ioc.stop();
    for (auto& t : threads)
        t.join();
    std::fprintf(stderr, "svr-server: stopped\n");
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    std::signal(SIGPIPE, SIG_IGN); // a closed stdout or socket is an error code, not a death
    for (int i = 1; i < argc; ++i)
        if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
            std::fputs(kServerUsage, stdout);
            return 0;
        }
    ServerOptions options;
    try {
        options = parseServerOptions(argc, argv, std::getenv("SVR_TOKEN"));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-server: %s\n", e.what());
        return 2;
    }
    try {
        return serve(options);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-server: %s\n", e.what());
        return 2;
    }
}
