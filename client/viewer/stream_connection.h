// The stream's network side, on a thread of its own: a Beast WebSocket to /api/v1/stream, the
// hello (rebuilt from the client's state at every connection, so a restarted server gets the
// view back), numbered inputs stamped with the client's clock, and reconnection with the
// browser viewer's backoff (0.5 s doubling to 10 s, jittered; 1008 and 1009 are not retried).
// Handlers run on the network thread: they must be short (hand frames on, never decode here).
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "client/viewer/client_options.h"

namespace svr::client {

enum class LinkState { Connecting, Open, Retrying, Refused, Failed };

struct LinkEvent {
    LinkState state = LinkState::Connecting;
    std::string detail; // what went wrong, for Retrying, Refused and Failed
    int attempt = 0;    // retries so far
    double delayMs = 0; // Retrying: the wait before the next attempt
    int closeCode = 0;  // the server's close code, when it sent one
};

// For a status line: "open", "connecting to HOST:PORT", "retrying in 1.2 s", "refused: ...".
std::string describe(const LinkEvent& event, const ServerAddress& server);

struct StreamHandlers {
    std::function<void(const nlohmann::json& message)> onText; // ready, error, notice, ...
    std::function<void(std::string&& message)> onBinary;       // a frame, undecoded
    std::function<void(const LinkEvent& event)> onState;
};

struct ConnectionPolicy {
    bool reconnect = true;                          // false: the first failure is final (Failed)
    std::chrono::milliseconds connectTimeout{5000}; // TCP connect and WebSocket handshake
};

class StreamConnection {
public:
    StreamConnection(ServerAddress server, StreamHandlers handlers, ConnectionPolicy policy);
    ~StreamConnection();
    StreamConnection(const StreamConnection&) = delete;
    StreamConnection& operator=(const StreamConnection&) = delete;

    // The hello of the next (re)connection: dataset, token, view, settings (type, seq and time
    // are added). Thread-safe.
    void setHello(nlohmann::json hello);
    void start();
    // Closes the stream (1000) and joins the thread, within about a second.
    void stop();

    // Sends an input with the next seq and the client's time (returned in `seq`); false, and
    // nothing sent, while no stream is ready (the next hello carries the state). Thread-safe.
    bool sendInput(nlohmann::json message, std::uint64_t* seq = nullptr);
    // interaction start/end: not inputs, so no seq.
    void sendInteraction(bool start);
    bool isOpen() const { return mOpen.load(); }
    // The seq of the newest input or hello sent.
    std::uint64_t lastSeq() const { return mSeq.load(); }

    // The client's clock in ms (steady, from the first call): the `time` of inputs.
    static double nowMs();

private:
    class Session;
    void connect();
    void scheduleRetry(const std::string& why, int closeCode);
    void post(std::string text);
    void onSessionEnded(Session* session, const std::string& why, int closeCode);

    struct Impl;
    std::unique_ptr<Impl> mImpl;
    ServerAddress mServer;
    StreamHandlers mHandlers;
    ConnectionPolicy mPolicy;
    std::mutex mHelloMutex;
    nlohmann::json mHello;
    std::atomic<bool> mOpen{false};
    std::atomic<std::uint64_t> mSeq{0};
    std::atomic<bool> mStopped{false};
    int mAttempt = 0; // network thread only
    std::thread mThread;
};

} // namespace svr::client
