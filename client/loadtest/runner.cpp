#include "loadtest/runner.h"

#include <csignal>
#include <cstdio>
#include <random>
#include <functional>
#include <thread>

#include <boost/asio/io_context.hpp>
#include <boost/asio/steady_timer.hpp>

#include "loadtest/stream_session.h"

namespace svr::loadtest {

namespace net = boost::asio;

namespace {

std::atomic<int> gSignals{0};

extern "C" void onSignal(int) {
    gSignals.fetch_add(1);
}

// Runs `io` on the threads until every session is gone, Ctrl-C twice, or the guard's time.
void runBounded(net::io_context& io, const Options& o, const RunContext& run,
                std::atomic<bool>& stop, std::atomic<int>& live) {
    const auto guardUntil =
        run.deadline + std::chrono::milliseconds(int((o.drainS + 2 * o.timeoutS + 5) * 1000));
    net::steady_timer guard(io);
    std::function<void()> tick = [&] {
        guard.expires_after(std::chrono::milliseconds(50));
        guard.async_wait([&](boost::system::error_code ec) {
            if (ec) return;
            if (gSignals.load() > 0) stop.store(true);
            if (gSignals.load() > 1 || Clock::now() > guardUntil) return io.stop();
            if (live.load() == 0) return; // everything finished: run() returns
            tick();
        });
    };
    tick();
    std::vector<std::thread> threads;
    for (int i = 1; i < o.threads; ++i)
        threads.emplace_back([&io] { io.run(); });
    io.run();
    for (auto& t : threads)
        t.join();
}

// "lt-" and 8 random hex digits: the sessions of two runs get different ids (and servers).
std::string randomSessionPrefix() {
    std::random_device random;
    char text[16];
    std::snprintf(text, sizeof text, "lt-%08x", unsigned(random()));
    return text;
}

} // namespace

void installSignalHandlers() {
    struct sigaction action {};
    action.sa_handler = onSignal;
    sigemptyset(&action.sa_mask);
    action.sa_flags = SA_RESTART;
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
}

bool interrupted() {
    return gSignals.load() > 0;
}

double sessionStartDelayMs(const Options& o, const client::CameraPath& path, int index) {
    return std::fmod(double(index) * o.staggerMs, std::max(1.0, path.durationMs()));
}

StreamRun runStream(const Options& o, const client::CameraPath& path) {
    std::atomic<bool> stop{interrupted()};
    std::atomic<int> live{0};
    StreamRun out;
    out.sessions.resize(std::size_t(o.sessions));
    {
        net::io_context io(o.threads);
        RunContext run{&o, &path, Clock::now(), {}, &stop, &live};
        run.deadline = run.start + std::chrono::milliseconds(std::int64_t(o.durationS * 1000));
        const std::string prefix = o.sessionPrefix.empty() ? randomSessionPrefix() : o.sessionPrefix;
        for (int i = 0; i < o.sessions; ++i) {
            out.sessions[std::size_t(i)].index = i;
            out.sessions[std::size_t(i)].sessionId = prefix + "-" + std::to_string(i);
            const double delay = sessionStartDelayMs(o, path, i);
            std::make_shared<StreamSession>(io, run, out.sessions[std::size_t(i)], delay)->start();
        }
        runBounded(io, o, run, stop, live);
        out.runMs = run.msSinceStart();
    } // pending handlers (after a hard stop) are destroyed with the io_context
    for (auto& s : out.sessions)
        if (s.endMs < 0) {
            s.endMs = out.runMs;
            s.errors.push_back(
                {out.runMs, "stopped", "the run was cut off before this session finished"});
        }
    return out;
}

HttpRun runHttp(const Options& o, const std::vector<nlohmann::json>& requests) {
    std::atomic<bool> stop{interrupted()};
    std::atomic<int> live{0};
    HttpRun out;
    out.clients.resize(std::size_t(o.sessions));
    {
        net::io_context io(o.threads);
        RunContext run{&o, nullptr, Clock::now(), {}, &stop, &live};
        run.deadline = run.start + std::chrono::milliseconds(std::int64_t(o.durationS * 1000));
        startHttpClients(io, run, requests, out.clients);
        runBounded(io, o, run, stop, live);
        out.runMs = run.msSinceStart();
    }
    return out;
}

} // namespace svr::loadtest
