// The render API both backends implement and the server calls: render(dataset, view) gives an
// RGBA image and the frame's statistics. makeRenderer() is the one place backends are chosen.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "octree/brick_provider.h"
#include "render/camera.h"
#include "render/geometry.h"
#include "render/shading.h"
#include "render/transfer_function.h"

namespace svr {

constexpr int kMaxImageSide = 4096;

// Everything that determines one frame (docs/PROTOCOL.md gives its JSON form).
struct View {
    CameraParams camera;
    TransferFunctionSpec transferFunction;
    Method method = Method::Split;
    float tolerance = 8.f;        // pixels a voxel may project to
    int width = 800, height = 600;
    Rgba background{0.f, 0.f, 0.f, 1.f}; // straight (not premultiplied) RGBA, 0..1
    Lighting lighting;
    bool clip = false;            // clip box in world mm (volume frame); off: the whole volume
    Box clipBox;
};

// Options that are not part of what the user sees.
struct RenderOptions {
    bool floatImage = false; // also return the premultiplied float accumulation (evaluation)
    bool skipEmpty = true;   // empty-space skipping; off only to test that it changes nothing
    // GPU: wait until every brick the cut needs is resident (as far as the pool holds them),
    // so the frame is final. Off for interactive frames: draw missing bricks from resident
    // ancestors now, keep loading in the background, and say the frame is not final.
    bool waitForBricks = true;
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
    bool final = true;
};

struct RenderResult {
    RenderImage image;
    RenderStats stats;
};

class Renderer {
public:
    virtual ~Renderer() = default;
    virtual const char* name() const = 0;
    // Throws svr::Error for an invalid view (validate(View)); thread-safe (calls serialise).
    virtual RenderResult render(BrickProvider& provider, const View& view,
                                const RenderOptions& options = {}) = 0;
    // Call before destroying (or reopening) a provider this renderer has drawn: it drops what
    // the backend keeps of it (cached bricks; on the GPU, the pool and the loads in flight,
    // which still read from it). Backends recognise a provider by its address until then.
    virtual void forget(const BrickProvider& provider) = 0;
};

// "cpu" or "cuda". Asking for cuda in a build without the CUDA backend is an svr::Error.
// threads: CPU worker threads, 0 = one per hardware thread.
std::unique_ptr<Renderer> makeRenderer(const std::string& backend, unsigned threads = 0);

// Checks a view before rendering: camera (camera.h validate), size 1..4096 per side, tolerance
// finite and >= 0, lighting and background finite, clip box finite with lo < hi.
void validate(const View& view, const char* what);

// A view that frames the whole volume from a three-quarter angle, with the preset suited to
// its kind: "labels" for label volumes, "ct-bone" for Hounsfield data, "mri" otherwise.
View defaultView(const VolumeInfo& volume);

// A view of the whole volume from azimuth/elevation (degrees; azimuth 0 looks along +y, from
// the front of the patient in RAS-like data), at `distanceScale` times the distance at which
// the bounding sphere fills the view; the same preset choice as defaultView.
View orbitView(const VolumeInfo& volume, float azimuthDeg, float elevationDeg, float distanceScale);

// Stats as the JSON object svr-render prints and the server reports.
std::string statsToJson(const RenderStats& stats);

} // namespace svr
