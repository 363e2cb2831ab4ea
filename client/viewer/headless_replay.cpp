#include "client/viewer/headless_replay.h"

#include <algorithm>
#include <condition_variable>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <mutex>

#include "client/core/camera_path.h"
#include "client/core/stream_frame.h"
#include "client/viewer/replay_stats.h"
#include "client/viewer/stream_connection.h"
#include "core/error.h"

namespace svr::client {

namespace {

using nlohmann::json;

void writeFile(const std::string& path, const std::string& bytes) {
    std::ofstream f(path, std::ios::binary);
    f.write(bytes.data(), std::streamsize(bytes.size()));
    if (!f) throw fileError(path, "cannot write: " + errnoText());
}

class Replay {
public:
    Replay(const ClientOptions& o, CameraPath path)
        : mOptions(o), mPath(std::move(path)),
          mConnection(o.server, handlers(),
                      ConnectionPolicy{false, std::chrono::milliseconds(std::int64_t(
                                                  std::min(o.timeoutS, 10.0) * 1000))}) {
        mLog.dataset = o.dataset;
        mLog.path = o.pathFile;
        mLog.width = o.width;
        mLog.height = o.height;
        mLog.steps = mPath.steps.size();
        mLog.pathMs = mPath.durationMs();
    }

    int run() {
        json view{{"size", {mOptions.width, mOptions.height}}};
        if (!mOptions.method.empty()) view["method"] = mOptions.method;
        json hello{{"dataset", mOptions.dataset},
                   {"view", view},
                   {"settings", {{"stillFormat", mOptions.stillFormat}}}};
        if (!mOptions.token.empty()) hello["token"] = mOptions.token;
        mConnection.setHello(hello);
        mConnection.start();
        const double timeoutMs = mOptions.timeoutS * 1000;
        pump(StreamConnection::nowMs() + timeoutMs, [&] { return mReady; });
        if (!mReady && mFailure.empty())
            mFailure = "no ready from " + mOptions.server.hostHeader() + " within " +
                       std::to_string(int(mOptions.timeoutS)) +
                       " s (raise --timeout or check the server)";
        if (mFailure.empty()) replay();
        mConnection.stop();
        take();
        return finish();
    }

private:
    StreamHandlers handlers() {
        StreamHandlers h;
        h.onText = [this](const json& m) { inbox([&] { mTexts.push_back(m); }); };
        h.onState = [this](const LinkEvent& e) { inbox([&] { mStates.push_back(e); }); };
        h.onBinary = [this](std::string&& data) {
            const double now = StreamConnection::nowMs();
            inbox([&] { mFrames.push_back({now, std::move(data)}); });
        };
        return h;
    }

    template <class F> void inbox(F&& f) {
        {
            std::lock_guard<std::mutex> lock(mMutex);
            f();
        }
        mWake.notify_one();
    }

    void replay() {
        mStart = StreamConnection::nowMs();
        mLog.inputs.push_back({mConnection.lastSeq(), -1, 0}); // the hello
        for (std::size_t i = 0; i < mPath.steps.size() && mFailure.empty(); ++i) {
            const PathStep& step = mPath.steps[i];
            pump(mStart + step.timeMs, [] { return false; });
            if (!mFailure.empty()) break;
            if (step.interaction == std::optional<std::string>("start"))
                mConnection.sendInteraction(true);
            if (step.view) {
                std::uint64_t seq = 0;
                if (!mConnection.sendInput(json{{"type", "view"}, {"view", *step.view}}, &seq)) {
                    mFailure = "the stream closed before step " + std::to_string(i);
                    break;
                }
                mLog.inputs.push_back({seq, int(i), StreamConnection::nowMs() - mStart});
            }
            if (step.interaction == std::optional<std::string>("end")) {
                mConnection.sendInteraction(false);
                stillPeriod();
            }
        }
        if (!mFailure.empty()) return;
        stillPeriod();
        // The last input's final frame, however long the refinement takes (bounded).
        const std::uint64_t lastSeq = mLog.inputs.back().seq;
        const double last = StreamConnection::nowMs();
        pump(last + mOptions.timeoutS * 1000, [&] { return mFinals.count(lastSeq) != 0; });
        if (mFinals.count(lastSeq)) {
            mLog.lastFinal = true;
            mLog.lastTimeToFinalMs = mFinals[lastSeq];
        }
        if (!mLog.lastFinal && mFailure.empty())
            mFailure = "no final frame within " + std::to_string(int(mOptions.timeoutS)) +
                       " s after the last input (raise --timeout, or the server is overloaded)";
    }

    // A still period rests on the newest input (once, however many ends follow it).
    void stillPeriod() {
        const std::uint64_t seq = mLog.inputs.back().seq;
        if (mLog.stillInputs.empty() || mLog.stillInputs.back() != seq)
            mLog.stillInputs.push_back(seq);
    }

    // Handles what arrives until `deadline` (client clock), `done()` or a failure.
    void pump(double deadline, const std::function<bool()>& done) {
        for (;;) {
            take();
            if (done() || !mFailure.empty()) return;
            const double left = deadline - StreamConnection::nowMs();
            if (left <= 0) return;
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait_for(lock, std::chrono::microseconds(std::int64_t(left * 1000)),
                           [&] { return !mFrames.empty() || !mTexts.empty() || !mStates.empty(); });
        }
    }

    void take() {
        std::deque<std::pair<double, std::string>> frames;
        std::vector<json> texts;
        std::vector<LinkEvent> states;
        {
            std::lock_guard<std::mutex> lock(mMutex);
            frames.swap(mFrames);
            texts.swap(mTexts);
            states.swap(mStates);
        }
        for (const auto& [receivedMs, data] : frames)
            frame(receivedMs, data);
        for (const json& m : texts) {
            const std::string type = m.value("type", "");
            mLog.textBytes += m.dump().size();
            if (type == "ready")
                mReady = true;
            else if (type == "error")
                mLog.errors.push_back("the server: " + m.value("message", std::string("?")));
            else if (type == "notice")
                mLog.notices.push_back(m.value("message", std::string("?")));
        }
        for (const LinkEvent& e : states)
            if ((e.state == LinkState::Failed || e.state == LinkState::Refused) && mFailure.empty())
                mFailure = e.detail + (mReady ? "" : " (check the URL, --dataset and --token)");
    }

    // Parsed and written on this thread: the network thread only queues.
    void frame(double receivedMs, const std::string& data) {
        FrameMessage m;
        try {
            m = parseFrameMessage(data);
        } catch (const std::exception& e) {
            mLog.errors.push_back(std::string("a frame did not parse: ") + e.what());
            return;
        }
        ReplayFrame f;
        char name[40];
        std::snprintf(name, sizeof name, "frame-%06zu.%s", mLog.frames.size(),
                      m.header.value("format", "jpeg") == "png" ? "png" : "jpg");
        f.file = name;
        writeFile(mOptions.outDir + "/" + f.file, m.image);
        f.receivedMs = receivedMs; // absolute until finish()
        f.bytes = data.size();
        const auto time = m.header.find("clientTime");
        if (time != m.header.end() && time->is_number())
            f.latencyMs = receivedMs - time->get<double>();
        if (m.header.value("final", false))
            mFinals[m.header.value("input", std::uint64_t(0))] = f.latencyMs;
        f.header = std::move(m.header);
        mLog.frames.push_back(std::move(f));
    }

    int finish() {
        const double start = mStart > 0 ? mStart : StreamConnection::nowMs();
        for (ReplayFrame& f : mLog.frames)
            f.receivedMs -= start;
        mLog.endMs = StreamConnection::nowMs() - start;
        if (!mFailure.empty()) mLog.errors.push_back(mFailure);
        const json stats = replayStats(mLog);
        writeFile(mOptions.outDir + "/stats.json", stats.dump(2) + "\n");
        if (!mOptions.quiet) {
            std::fputs(summaryTable(stats).c_str(), stdout);
            std::printf("  wrote %zu frames and stats.json to %s\n", mLog.frames.size(),
                        mOptions.outDir.c_str());
            std::fflush(stdout);
        }
        if (!mFailure.empty()) {
            std::fprintf(stderr, "svr-client: %s\n", mFailure.c_str());
            return 1;
        }
        if (!mLog.errors.empty()) {
            std::fprintf(stderr, "svr-client: %zu errors from the server, the first: %s\n",
                         mLog.errors.size(), mLog.errors.front().c_str());
            return 1;
        }
        return 0;
    }

    const ClientOptions& mOptions;
    CameraPath mPath;
    ReplayLog mLog;
    std::mutex mMutex; // what the network thread hands over
    std::condition_variable mWake;
    std::deque<std::pair<double, std::string>> mFrames; // arrival time, the message
    std::vector<json> mTexts;
    std::vector<LinkEvent> mStates;
    bool mReady = false;
    std::string mFailure;
    double mStart = 0;
    std::map<std::uint64_t, double> mFinals; // input -> its final frame's time to final
    StreamConnection mConnection;            // last: stopped before what its thread uses goes
};

} // namespace

int runHeadless(const ClientOptions& options) {
    CameraPath path;
    try {
        path = loadCameraPath(options.pathFile);
        std::error_code ec;
        std::filesystem::create_directories(options.outDir, ec);
        if (ec || !std::filesystem::is_directory(options.outDir))
            throw Error("--out " + options.outDir + ": cannot create the folder" +
                        (ec ? ": " + ec.message() : ""));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "svr-client: %s\n", e.what());
        return 2;
    }
    Replay replay(options, std::move(path));
    return replay.run();
}

} // namespace svr::client
