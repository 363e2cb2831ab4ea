// One render worker's service: a queue of frame jobs served by a few threads (never the I/O
// threads), each job rendered by the worker's Renderer into renderer host memory and encoded
// there (JPEG from YCbCr planes, PNG from RGBA). Jobs run in the order they came; a stream
// session has at most one job queued or running, so sessions take turns. A server has one per
// GPU (or per --workers on the CPU): net/render_workers.h.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "render/renderer.h"
#include "store/dataset_registry.h"

namespace svr::net {

enum class ImageFormat { Jpeg, Png };
const char* mimeType(ImageFormat format);

struct FrameJob {
    std::shared_ptr<Dataset> dataset;
    View view;
    RenderOptions options;              // options.cancel is set from `cancel`
    std::shared_ptr<CancelToken> cancel; // may be null
    ImageFormat format = ImageFormat::Jpeg;
    int quality = 90;                    // JPEG quality 1..100
    std::shared_ptr<FrameContext> context; // the session's; null: the worker's own
};

struct EncodedFrame {
    std::vector<std::uint8_t> bytes; // the JPEG or PNG file (empty when cancelled)
    ImageFormat format = ImageFormat::Jpeg;
    RenderStats stats;
    double queueMs = 0, renderMs = 0, encodeMs = 0;
};

class RenderService {
public:
    // Called on a render worker: the frame, or the error that stopped it (svr::Error for a bad
    // view, anything else for a failure of the renderer).
    using Done = std::function<void(std::exception_ptr error, EncodedFrame frame)>;

    // framesAtOnce: threads, each rendering one frame at a time (0: 2 on the CPU backend, 8 on
    // the GPU).
    RenderService(std::unique_ptr<Renderer> renderer, unsigned framesAtOnce, std::size_t maxQueued);
    ~RenderService(); // shutdown()

    Renderer& renderer() { return *mRenderer; }
    std::shared_ptr<FrameContext> makeContext();

    // Queues a job; false when the queue is full (the caller answers 503) or shut down.
    bool submit(FrameJob job, Done done);
    // Cancels what is queued (each Done is called with a cancelled frame), lets the running
    // frames finish, and joins the workers.
    void shutdown();

    std::size_t queued() const;
    // Jobs queued or rendering now: the load a new job would wait behind.
    std::size_t load() const;
    unsigned framesAtOnce() const { return mFramesAtOnce; }
    std::uint64_t framesRendered() const { return mFramesRendered.load(); }
    // Brick bytes the renderer held after its latest frame.
    std::uint64_t bytesResident() const { return mBytesResident.load(); }

private:
    struct Pending {
        FrameJob job;
        Done done;
        std::chrono::steady_clock::time_point queuedAt;
    };
    struct WorkerState;
    void work(WorkerState& state);
    EncodedFrame run(Pending& p, WorkerState& state);

    std::unique_ptr<Renderer> mRenderer;
    std::size_t mMaxQueued;
    unsigned mFramesAtOnce = 0;
    std::size_t mRunning = 0; // under mMutex
    std::atomic<std::uint64_t> mFramesRendered{0}, mBytesResident{0};
    mutable std::mutex mMutex;
    std::condition_variable mWake;
    std::deque<Pending> mQueue;
    bool mStop = false;
    std::vector<std::unique_ptr<WorkerState>> mStates;
    std::vector<std::thread> mThreads;
};

} // namespace svr::net
