// Several render workers in one server: the --gpus forms, the placement policy of RenderWorkers
// (sessions to the fewest sessions, HTTP renders to the shortest queue) on renderers that hold
// their frames until the test lets them go, and the real svr-server with --workers 2, where
// two sessions land on two workers and each session's frames are rendered by its own.
#include <gtest/gtest.h>

#include <condition_variable>
#include <future>
#include <mutex>

#include "core/error.h"
#include "net/render_workers.h"
#include "net/server_options.h"
#include "server_fixture.h"
#include "store/dataset_registry.h"
#include "stream_client.h"

namespace svr::test {
namespace {

using nlohmann::json;
using net::parseGpus;

TEST(Gpus, AllACountAndListsNameTheDevices) {
    EXPECT_EQ(parseGpus("all", 3), (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(parseGpus("2", 3), (std::vector<int>{0, 1}));
    EXPECT_EQ(parseGpus("0,0", 1), (std::vector<int>{0, 0}));
    EXPECT_EQ(parseGpus("2,0", 3), (std::vector<int>{2, 0}));
    EXPECT_EQ(parseGpus("1,", 2), (std::vector<int>{1}));
}

TEST(Gpus, DevicesThatDoNotExistAndBadFormsAreErrors) {
    for (const char* bad : {"3", "0,2", "all", "x", "-1,0", ",", "0", "1.5"})
        EXPECT_THROW(parseGpus(bad, bad == std::string("all") || bad == std::string("0") ? 0 : 2),
                     Error)
            << bad;
    EXPECT_THROW(parseGpus("abc", -1), Error);
    EXPECT_NO_THROW(parseGpus("7,7", -1)); // the form only: devices are checked when opened
}

TEST(Gpus, TheServerRefusesGpusOnTheCpuAndWorkersOnCuda) {
    auto refuses = [](std::vector<std::string> args, const std::string& says) {
        TempDir log("workers-option");
        std::vector<std::string> all{kServerBinary, "--data", testDataDir()};
        all.insert(all.end(), args.begin(), args.end());
        Process p(all, {}, log.file("stderr.txt"));
        EXPECT_EQ(p.waitExit(10s), 2);
        EXPECT_NE(p.stderrText().find(says), std::string::npos) << p.stderrText();
    };
    refuses({"--backend", "cpu", "--gpus", "1"}, "--gpus needs the CUDA backend");
    refuses({"--backend", "cuda", "--workers", "2"}, "--workers is for the CPU backend");
    refuses({"--workers", "0"}, "--workers must be 1..256");
    refuses({"--gpus", "a,b"}, "is not a device number");
    refuses({"--gpus", "0"}, "the count must be 1..256");
}

// A renderer whose frames wait until release(): the test decides when a worker is busy.
class HeldRenderer : public Renderer {
public:
    const char* name() const override { return "cpu"; }
    std::unique_ptr<FrameContext> makeContext() override { return std::make_unique<FrameContext>(); }
    RenderStats render(FrameContext&, BrickProvider&, const View&, const RenderOptions&,
                       const FrameOutput&) override {
        std::unique_lock<std::mutex> lock(mMutex);
        ++mStarted;
        mChanged.notify_all();
        mChanged.wait(lock, [this] { return mReleased; });
        return {};
    }
    void forget(const BrickProvider&) override {}
    void waitStarted(int n) {
        std::unique_lock<std::mutex> lock(mMutex);
        mChanged.wait_for(lock, 10s, [&] { return mStarted >= n; });
    }
    void release() {
        std::lock_guard<std::mutex> lock(mMutex);
        mReleased = true;
        mChanged.notify_all();
    }

private:
    std::mutex mMutex;
    std::condition_variable mChanged;
    int mStarted = 0;
    bool mReleased = false;
};

struct HeldWorkers {
    HeldWorkers() {
        std::vector<net::WorkerRenderer> renderers;
        for (int i = 0; i < 3; ++i) {
            auto r = std::make_unique<HeldRenderer>();
            held.push_back(r.get());
            renderers.push_back({"w" + std::to_string(i), std::move(r)});
        }
        workers = std::make_unique<net::RenderWorkers>(std::move(renderers), 1, 8);
    }
    ~HeldWorkers() {
        for (HeldRenderer* h : held)
            h->release();
        workers->shutdown();
    }
    // One PNG job on `worker`; its answer is counted in `done`.
    void submit(net::RenderWorker& worker) {
        net::FrameJob job;
        job.dataset = registry().open("ct");
        job.view = defaultView(job.dataset->store->volume());
        job.view.width = job.view.height = 4;
        job.format = net::ImageFormat::Png;
        ASSERT_TRUE(worker.service.submit(std::move(job),
                                          [this](std::exception_ptr, net::EncodedFrame) { ++done; }));
    }
    static DatasetRegistry& registry() {
        static DatasetRegistry r(testDataDir(), RegistryOptions{64u << 20, {}});
        return r;
    }
    std::vector<HeldRenderer*> held;
    std::unique_ptr<net::RenderWorkers> workers;
    std::atomic<int> done{0};
};

TEST(RenderWorkers, SessionsGoToTheWorkerWithTheFewestAndComeBackWhereOneLeft) {
    HeldWorkers h;
    auto& w = *h.workers;
    std::vector<std::string> placed;
    for (int i = 0; i < 6; ++i)
        placed.push_back(w.placeSession().name);
    EXPECT_EQ(placed, (std::vector<std::string>{"w0", "w1", "w2", "w0", "w1", "w2"}));
    w.releaseSession(w[1]);
    EXPECT_EQ(w.placeSession().name, "w1");
    for (std::size_t i = 0; i < w.size(); ++i)
        EXPECT_EQ(w[i].sessions.load(), 2);
}

TEST(RenderWorkers, AnHttpRenderGoesToTheShortestQueue) {
    HeldWorkers h;
    auto& w = *h.workers;
    h.submit(w[0]);
    h.submit(w[0]);
    h.submit(w[1]);
    h.held[0]->waitStarted(1);
    h.held[1]->waitStarted(1);
    EXPECT_EQ(w[0].service.load(), 2u);
    EXPECT_EQ(w[1].service.load(), 1u);
    EXPECT_EQ(w.forRequest().name, "w2");
    h.submit(w[2]);
    h.held[2]->waitStarted(1);
    // Loads 2, 1, 1 and no sessions: a session goes to the least load, the lower index first.
    EXPECT_EQ(w.placeSession().name, "w1");
    // A tie of loads goes to the fewer sessions.
    EXPECT_EQ(w.forRequest().name, "w2");
    w[2].sessions += 2;
    EXPECT_EQ(w.forRequest().name, "w1");
    w[2].sessions -= 2;
    for (HeldRenderer* r : h.held)
        r->release();
    for (int i = 0; i < 200 && h.done.load() < 4; ++i)
        std::this_thread::sleep_for(10ms);
    EXPECT_EQ(h.done.load(), 4);
    EXPECT_EQ(w.queued(), 0u);
}

// svr_worker_<what>{worker="NAME"} from /metrics, or -1 when absent.
double workerMetric(unsigned short port, const std::string& what, const std::string& worker) {
    const std::string text = httpGet(port, "/metrics").body();
    const std::string key = "\nsvr_worker_" + what + "{worker=\"" + worker + "\"} ";
    const std::size_t at = text.find(key);
    return at == std::string::npos ? -1 : std::stod(text.substr(at + key.size()));
}

json hello(int w = 96, int h = 72) {
    return json{{"type", "hello"}, {"dataset", "ct"}, {"view", {{"size", {w, h}}}},
                {"settings", {{"stillDelayMs", 30}}}};
}

json camera(std::uint64_t seq) {
    const double a = 0.4 * double(seq);
    return json{{"type", "camera"}, {"seq", seq},
                {"camera", {{"position", {24 + 100 * std::cos(a), 20 + 100 * std::sin(a), 40}},
                            {"focalPoint", {24, 20, 16}}, {"viewUp", {0, 0, 1}}}}};
}

std::string readyWorker(StreamClient& c) {
    StreamMessage m = c.read();
    EXPECT_EQ(m.json.value("type", ""), "ready") << m.json.dump();
    return m.json.value("worker", "");
}

TEST(ServerWorkers, TwoSessionsLandOnTwoWorkersAndEachIsRenderedByItsOwn) {
    ServerProcess server({"--workers", "2"});
    const json health = json::parse(httpGet(server.port(), "/healthz").body());
    EXPECT_EQ(health["workers"], 2);
    auto a = std::make_unique<StreamClient>(server.port());
    a->send(hello());
    const std::string wa = readyWorker(*a);
    a->readUntilFinal();
    StreamClient b(server.port());
    b.send(hello());
    const std::string wb = readyWorker(b);
    b.readUntilFinal();
    ASSERT_NE(wa, wb);
    for (const std::string& w : {wa, wb}) {
        EXPECT_TRUE(w == "cpu:0" || w == "cpu:1") << w;
        EXPECT_EQ(workerMetric(server.port(), "sessions", w), 1);
    }
    // Session b moves; only b's worker renders.
    const double aFrames = workerMetric(server.port(), "frames_total", wa);
    const double bFrames = workerMetric(server.port(), "frames_total", wb);
    std::vector<StreamMessage> frames;
    for (std::uint64_t seq = 1; seq <= 4; ++seq)
        b.send(camera(seq));
    b.readUntilFinal(&frames);
    EXPECT_EQ(workerMetric(server.port(), "frames_total", wa), aFrames);
    EXPECT_GE(workerMetric(server.port(), "frames_total", wb), bFrames + double(frames.size()) + 1);
    // a leaves: its worker has no session, and the next session goes there.
    a.reset();
    for (int i = 0; i < 300 && workerMetric(server.port(), "sessions", wa) != 0; ++i)
        std::this_thread::sleep_for(10ms);
    EXPECT_EQ(workerMetric(server.port(), "sessions", wa), 0);
    StreamClient c(server.port());
    c.send(hello());
    EXPECT_EQ(readyWorker(c), wa);
    c.readUntilFinal();
    // An HTTP render is served while both hold sessions.
    HttpResponse r = httpPost(server.port(), "/api/v1/render", R"({"dataset": "ct", "size": [32, 24]})");
    EXPECT_EQ(r.result_int(), 200) << r.body();
}

} // namespace
} // namespace svr::test
