// The render API both backends implement and the server calls. One renderer serves many
// sessions: each session owns a cheap FrameContext, frames of different contexts run
// concurrently, and the image goes into memory the caller owns (RGBA, or the YCbCr 4:2:0
// planes a JPEG encoder takes). makeRenderer() is the one place backends are chosen.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <mutex>
#include <memory>
#include <string>
#include <vector>

#include "octree/brick_provider.h"
#include "render/camera.h"
#include "render/cut.h"
#include "render/geometry.h"
#include "render/shading.h"
#include "render/transfer_function.h"

namespace svr {

constexpr int kMaxImageSide = 4096;

// "composite" or "maximum" (the view JSON's blendMode, svr-render --blend); any other name is
// an svr::Error that lists the two.
BlendMode parseBlendMode(const std::string& name);
const char* toString(BlendMode blend);

// Everything that determines one frame (docs/PROTOCOL.md gives its JSON form).
struct View {
    CameraParams camera;
    TransferFunctionSpec transferFunction;
    Method method = Method::Split;
    BlendMode blend = BlendMode::Composite; // compositing or maximum intensity projection
    // Linear: each sample's transfer function averaged over the values its step passes
    // (linear through the sample along its gradient), so that a thin band of the transfer
    // function between two samples still counts (ray_caster.h); off: read at the sample.
    bool preintegration = false;
    float tolerance = 8.f;        // pixels a voxel may project to
    int width = 800, height = 600;
    Rgba background{0.f, 0.f, 0.f, 1.f}; // straight (not premultiplied) RGBA, 0..1
    Lighting lighting;
    bool clip = false;            // clip box in world mm (volume frame); off: the whole volume
    Box clipBox;
};

// Ends a frame early. Another thread cancels it (the latest input wins) or a deadline passes;
// the backends look at it between tiles (CPU) and while waiting for bricks (GPU).
class CancelToken {
public:
    using Clock = std::chrono::steady_clock;
    void cancel() { mCancelled.store(true, std::memory_order_relaxed); }
    void setDeadline(Clock::time_point when) {
        mDeadline.store(when.time_since_epoch().count(), std::memory_order_relaxed);
    }
    bool cancelled() const {
        return mCancelled.load(std::memory_order_relaxed) ||
               Clock::now().time_since_epoch().count() >= mDeadline.load(std::memory_order_relaxed);
    }

private:
    std::atomic<bool> mCancelled{false};
    std::atomic<Clock::rep> mDeadline{std::numeric_limits<Clock::rep>::max()};
};

// The widest edge band RenderOptions::splitEdgeWidth may ask for, level-0 voxels.
constexpr float kMaxSplitEdgeWidth = 4.f;

// Options that are not part of what the user sees.
struct RenderOptions {
    bool floatImage = false; // also return the premultiplied float accumulation (evaluation)
    bool skipEmpty = true;   // empty-space skipping (bricks, and on the CPU macro cells and
                             // pixels); off only to test that it changes nothing
    // GPU: wait until every brick the cut needs is resident (as far as the pool holds them),
    // so the frame is final. Off for interactive frames: draw missing bricks from resident
    // ancestors now, keep loading in the background, and say the frame is not final.
    bool waitForBricks = true;
    const CancelToken* cancel = nullptr; // null: the frame runs to its end
    // Linear: the sampling step as a multiple of half a data voxel (1; 0.5 is the quarter-voxel
    // step of the evaluation's reference), in (0, 1].
    float linearStepScale = 1.f;
    // Linear: each pixel's samples at its own depth within their steps (ray_caster.h
    // pixelJitter), which turns the bands of equal sampling depth into fine noise.
    bool linearJitter = true;
    // Split, scalar volumes: a split voxel's plane drawn as a band this many level-0 voxels
    // wide through which the value goes linearly from B to F (ray_caster.h splitVoxel): the
    // edge as the data show it, a partial-volume step under trilinear reconstruction, whose
    // tent is 2 voxels wide; 0 draws a sharp step. Label volumes always get the step: the
    // values between two labels are other labels.
    float splitEdgeWidth = 2.f; // 0 .. kMaxSplitEdgeWidth
};

// Where a frame's pixels go: memory the caller owns. Rgba8 is straight alpha composited over
// the background, top row first (PNG, tests). Yuv420 is full-range BT.601 YCbCr as JFIF and
// libjpeg-turbo's tjCompressFromYUVPlanes take it: Y is width x height, Cb and Cr are
// ceil(width/2) x ceil(height/2), each chroma sample the mean of its 2x2 pixels; the planes are
// tightly packed (stride = plane width). Device memory only on the CUDA backend.
enum class PixelFormat { Rgba8, Yuv420 };
enum class MemoryKind { Host, Device };

struct FrameOutput {
    PixelFormat format = PixelFormat::Rgba8;
    MemoryKind memory = MemoryKind::Host;
    std::uint8_t* rgba = nullptr;      // Rgba8: width * height * 4 bytes
    std::uint8_t* planes[3] = {};      // Yuv420: Y, Cb, Cr
    float* rgbaF = nullptr;            // optional host, premultiplied, without background
};

// Bytes of the Y plane and of each chroma plane of a width x height Yuv420 frame.
inline std::size_t lumaBytes(int width, int height) { return std::size_t(width) * std::size_t(height); }
inline std::size_t chromaBytes(int width, int height) {
    return std::size_t((width + 1) / 2) * std::size_t((height + 1) / 2);
}

// Host memory for frame outputs: page-locked on the CUDA backend (so the planes cross PCIe at
// full speed), plain on the CPU backend.
class HostBuffer {
public:
    HostBuffer() = default;
    HostBuffer(std::uint8_t* data, std::size_t bytes, std::function<void(std::uint8_t*)> release)
        : mData(data), mBytes(bytes), mRelease(std::move(release)) {}
    ~HostBuffer() { reset(); }
    HostBuffer(HostBuffer&& o) noexcept { *this = std::move(o); }
    HostBuffer& operator=(HostBuffer&& o) noexcept {
        std::swap(mData, o.mData);
        std::swap(mBytes, o.mBytes);
        std::swap(mRelease, o.mRelease);
        return *this;
    }
    void reset() {
        if (mData && mRelease) mRelease(mData);
        mData = nullptr;
        mBytes = 0;
    }
    std::uint8_t* data() const { return mData; }
    std::size_t size() const { return mBytes; }

private:
    std::uint8_t* mData = nullptr;
    std::size_t mBytes = 0;
    std::function<void(std::uint8_t*)> mRelease;
};

struct RenderImage {
    int width = 0, height = 0;
    std::vector<std::uint8_t> rgba;  // straight alpha, composited over the background, top row first
    std::vector<float> rgbaF;        // premultiplied, without background (RenderOptions::floatImage)
};

struct RenderStats {
    double timeMs = 0;            // whole frame
    double cutMs = 0, fetchMs = 0, traceMs = 0;
    float tolerance = 0;
    std::vector<std::int64_t> levelHistogram; // cut leaves per data level
    std::int64_t cutNodes = 0;    // nodes of the flattened cut
    std::int64_t leaves = 0;
    std::int64_t bricksUsed = 0;  // leaves' bricks: payload bricks plus uniform (value-only) ones
    std::int64_t bricksMissing = 0; // leaves drawn from an ancestor (not final)
    std::int64_t bricksLoaded = 0;  // payload bricks fetched from the provider for this frame
    std::uint64_t cutBytes = 0;     // payload bytes the cut needed
    std::uint64_t bytesResident = 0; // payload bytes the backend holds after the frame
    std::uint64_t bytesUploaded = 0; // GPU: bytes copied to the device for this frame
    std::int64_t bricksBroken = 0;   // bricks that failed to read or decode: drawn as missing
    std::string problem;             // why bricks are broken (the first one's error), or empty
    bool cancelled = false;          // the CancelToken ended it: the pixels are not a frame
    bool final = true;               // every brick of the cut drawn, and not cancelled
};

struct RenderResult {
    RenderImage image;
    RenderStats stats;
};

// One session's state on a renderer: the previous frame's bricks, output scratch, and on the
// GPU its stream and device buffers. Cheap to make; one frame at a time per context.
class FrameContext {
public:
    virtual ~FrameContext() = default;
};

class Renderer {
public:
    virtual ~Renderer() = default;
    virtual const char* name() const = 0;

    virtual std::unique_ptr<FrameContext> makeContext() = 0;
    // Renders one frame into `output` (sized for view.width x view.height). Frames of different
    // contexts run concurrently and share the renderer's bricks; a context must not be used by
    // two calls at once. Throws svr::Error for an invalid view (validate(View)) or an output
    // that does not fit; bricks that fail to load are drawn as missing (RenderStats), not thrown.
    virtual RenderStats render(FrameContext& context, BrickProvider& provider, const View& view,
                               const RenderOptions& options, const FrameOutput& output) = 0;
    // Memory for host outputs (pinned where the backend benefits).
    virtual HostBuffer allocateHost(std::size_t bytes);

    // The RGBA image (and the float image with options.floatImage) in vectors, on `context`;
    // without one, on the renderer's own context (those calls serialise): for tools and tests.
    RenderResult renderImage(FrameContext& context, BrickProvider& provider, const View& view,
                             const RenderOptions& options = {});
    RenderResult render(BrickProvider& provider, const View& view, const RenderOptions& options = {});

    // Call before destroying (or reopening) a provider this renderer has drawn: it drops what
    // the backend keeps of it (on the GPU its resident bricks, and the loads queued or in
    // flight, which still read from it). Frames of it in flight finish first.
    virtual void forget(const BrickProvider& provider) = 0;

private:
    std::mutex mOwnMutex;
    std::unique_ptr<FrameContext> mOwnContext;
};

// "cpu" or "cuda". Asking for cuda in a build without the CUDA backend is an svr::Error.
// threads: CPU worker threads, 0 = one per hardware thread.
std::unique_ptr<Renderer> makeRenderer(const std::string& backend, unsigned threads = 0);

// Checks a view before rendering: camera (camera.h validate), size 1..4096 per side, tolerance
// finite and >= 0, lighting and background finite, clip box finite with lo < hi.
void validate(const View& view, const char* what);

// The anterior view of the whole volume with superior up, as 3D Slicer's first 3-D view
// (patient_view.h: from the dataset's directions), with the first preset that suits it
// (presets.h fittingPresets: "labels", "ct-bone" for Hounsfield units, "auto" otherwise).
View defaultView(const VolumeInfo& volume);

// A view of the whole volume from azimuth/elevation in the volume's own frame (degrees;
// azimuth 0 looks along +y from -y, elevation towards +z), at `distanceScale` times the
// distance at which the bounding sphere fills the view; the same preset choice as defaultView.
View orbitView(const VolumeInfo& volume, float azimuthDeg, float elevationDeg, float distanceScale);

// The stored value range of a provider for a method, computed once per dataset (by its id).
ValueRange cachedStoredRange(const BrickProvider& provider, Method method);

// Checks that `output` has the buffers its format needs (svr::Error otherwise).
void validate(const FrameOutput& output, bool deviceAllowed);

// Stats as the JSON object svr-render prints and the server reports.
std::string statsToJson(const RenderStats& stats);

} // namespace svr
