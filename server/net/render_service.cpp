#include "net/render_service.h"

#include <chrono>

#include "core/error.h"
#include "image/image.h"

namespace svr::net {

namespace {
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) {
    return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}
} // namespace

const char* mimeType(ImageFormat format) {
    return format == ImageFormat::Png ? "image/png" : "image/jpeg";
}

// A worker's own context (for jobs without one) and its output memory, grown on demand.
struct RenderService::WorkerState {
    std::shared_ptr<FrameContext> context;
    HostBuffer output;
};

RenderService::RenderService(std::unique_ptr<Renderer> renderer, unsigned framesAtOnce,
                             std::size_t maxQueued)
    : mRenderer(std::move(renderer)), mMaxQueued(std::max<std::size_t>(1, maxQueued)) {
    if (framesAtOnce == 0) framesAtOnce = std::string(mRenderer->name()) == "cuda" ? 8 : 2;
    mFramesAtOnce = framesAtOnce;
    for (unsigned i = 0; i < framesAtOnce; ++i)
        mStates.push_back(std::make_unique<WorkerState>());
    for (unsigned i = 0; i < framesAtOnce; ++i)
        mThreads.emplace_back([this, i] { work(*mStates[i]); });
}

RenderService::~RenderService() {
    shutdown();
}

std::shared_ptr<FrameContext> RenderService::makeContext() {
    return mRenderer->makeContext();
}

bool RenderService::submit(FrameJob job, Done done) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mStop || mQueue.size() >= mMaxQueued) return false;
        mQueue.push_back(Pending{std::move(job), std::move(done), Clock::now()});
    }
    mWake.notify_one();
    return true;
}

std::size_t RenderService::queued() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mQueue.size();
}

std::size_t RenderService::load() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mQueue.size() + mRunning;
}

void RenderService::shutdown() {
    std::deque<Pending> dropped;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mStop && mThreads.empty()) return;
        mStop = true;
        dropped.swap(mQueue);
    }
    mWake.notify_all();
    for (Pending& p : dropped) {
        EncodedFrame f;
        f.stats.cancelled = true;
        f.stats.final = false;
        p.done(nullptr, std::move(f));
    }
    for (auto& t : mThreads)
        t.join();
    mThreads.clear();
}

EncodedFrame RenderService::run(Pending& p, WorkerState& state) {
    FrameJob& job = p.job;
    EncodedFrame frame;
    frame.format = job.format;
    frame.queueMs = msSince(p.queuedAt);
    if (job.cancel) job.options.cancel = job.cancel.get();
    if (job.cancel && job.cancel->cancelled()) {
        frame.stats.cancelled = true;
        frame.stats.final = false;
        return frame;
    }
    validate(job.view, "view");
    const int w = job.view.width, h = job.view.height;
    const bool png = job.format == ImageFormat::Png;
    const std::size_t bytes =
        png ? std::size_t(w) * std::size_t(h) * 4 : lumaBytes(w, h) + 2 * chromaBytes(w, h);
    if (state.output.size() < bytes) state.output = mRenderer->allocateHost(bytes);
    FrameOutput out;
    if (png) {
        out.rgba = state.output.data();
    } else {
        out.format = PixelFormat::Yuv420;
        out.planes[0] = state.output.data();
        out.planes[1] = out.planes[0] + lumaBytes(w, h);
        out.planes[2] = out.planes[1] + chromaBytes(w, h);
    }
    if (!job.context) {
        if (!state.context) state.context = mRenderer->makeContext();
        job.context = state.context;
    }
    const auto renderStart = Clock::now();
    frame.stats = mRenderer->render(*job.context, *job.dataset->store, job.view, job.options, out);
    frame.renderMs = msSince(renderStart);
    mBytesResident.store(frame.stats.bytesResident);
    if (frame.stats.cancelled) return frame;
    ++mFramesRendered;
    const auto encodeStart = Clock::now();
    if (png) {
        frame.bytes = encodePng(out.rgba, w, h);
    } else {
        const std::uint8_t* planes[3] = {out.planes[0], out.planes[1], out.planes[2]};
        frame.bytes = encodeJpegFromYuv420(planes, w, h, job.quality);
    }
    frame.encodeMs = msSince(encodeStart);
    return frame;
}

void RenderService::work(WorkerState& state) {
    for (;;) {
        Pending p;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [this] { return mStop || !mQueue.empty(); });
            if (mQueue.empty()) return; // stopping
            p = std::move(mQueue.front());
            mQueue.pop_front();
            ++mRunning;
        }
        std::exception_ptr error;
        EncodedFrame frame;
        try {
            frame = run(p, state);
        } catch (...) {
            error = std::current_exception();
        }
        // The job's references (dataset, context) go before the callback returns control.
        Done done = std::move(p.done);
        p = Pending{};
        {
            std::lock_guard<std::mutex> lock(mMutex);
            --mRunning;
        }
        done(error, std::move(frame));
    }
}

} // namespace svr::net
