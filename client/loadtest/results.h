// What a load-test run measures, per session: every frame received, every burst of input,
// every error. Filled by the sessions on their strands, read by the report after the run.
// RunContext is what the sessions of a run share.
// Times are milliseconds on one steady clock from the run's start.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace svr::client {
struct CameraPath;
}

namespace svr::loadtest {

struct Options;
using Clock = std::chrono::steady_clock;

// What all sessions (or HTTP clients) of one run share: read-only while it runs, but for the
// stop flag (Ctrl-C).
struct RunContext {
    const Options* options = nullptr;
    const client::CameraPath* path = nullptr;
    Clock::time_point start;    // time 0 of every record
    Clock::time_point deadline; // no input (request) is sent after it
    std::atomic<bool>* stop = nullptr;
    std::atomic<int>* live = nullptr; // sessions (clients) not yet destroyed
    double msSinceStart() const {
        return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    }
};

enum class FrameKind { Interactive, Refine, Final };
const char* toString(FrameKind kind);

struct FrameRecord {
    double arrivalMs = 0;
    double latencyMs = -1;   // arrival minus the send time of the input it answers
    std::uint64_t seq = 0;   // the server's frame number
    std::uint64_t input = 0; // the input it answers
    int burst = -1;          // the burst of that input (-1: the hello's warm-up)
    FrameKind kind = FrameKind::Interactive;
    std::size_t bytes = 0;                          // the whole binary message
    double renderMs = 0, encodeMs = 0, queueMs = 0; // the server's, from the header
    double decodeMs = -1;                           // the client's (--decode), else -1
    float tau = 0;
};

// From a "start" (or the first view after a still period) to its last input; the final
// frame that answers that last input closes it.
struct BurstRecord {
    double startMs = 0;
    double lastInputMs = 0;
    std::uint64_t lastSeq = 0;
    int inputs = 0;
    double finalMs = -1; // arrival of the final frame for lastSeq, -1 if none came
};

struct ErrorRecord {
    double timeMs = 0;
    std::string kind; // connect, handshake, protocol, server, close, timeout, decode, write
    std::string message;
};

// A connection lost after the ready message and the session's way back.
struct ReconnectRecord {
    double lostMs = 0;
    std::string reason;  // what failed: "read: ...", "close: ..."
    double readyMs = -1; // the new server's ready message, -1 if it never came
    double frameMs = -1; // the first frame after it: a picture back (coarse while refining)
    double finalMs = -1; // the first final frame after it: the whole picture back
    std::string server;  // the ready message's server name
    int attempts = 1;    // connections tried
    std::string lastFailure; // why the last failed try failed, or ""
};

struct SessionResult {
    int index = 0;
    std::string sessionId;   // the stream URL's ?session= (what a proxy routes by)
    std::vector<std::string> servers; // the ready messages' server names, in order
    std::vector<ReconnectRecord> reconnects;
    int serverSession = -1;  // the ready message's session number
    double connectedMs = -1; // handshake done
    double warmupMs = -1;    // hello sent -> the hello's final frame
    double replayStartMs = -1, endMs = -1;
    std::vector<FrameRecord> frames; // after the warm-up
    std::vector<BurstRecord> bursts;
    std::vector<double> inputSentMs; // by input seq (0: the hello)
    std::uint64_t inputsSent = 0, inputsAnswered = 0;
    std::uint64_t framesDropped = 0; // gaps in the frame numbers (replaced before sending)
    std::uint64_t bytesReceived = 0; // after the warm-up, text and binary
    std::uint64_t notices = 0;
    std::vector<ErrorRecord> errors;
    bool completed = false; // reached the end of the run and closed cleanly
};

} // namespace svr::loadtest
