#include "render/renderer.h"

#include <cmath>
#include <map>
#include <mutex>
#include <utility>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "render/cpu_renderer.h"
#include "render/patient_view.h"
#include "render/presets.h"

#if defined(SVR_WITH_CUDA_RENDERER)
namespace svr::cuda {
// Defined by the CUDA backend (common/cuda/); linked into svr_render when it exists.
std::unique_ptr<Renderer> makeCudaRenderer();
} // namespace svr::cuda
#endif

namespace svr {

BlendMode parseBlendMode(const std::string& name) {
    if (name == "composite") return BlendMode::Composite;
    if (name == "maximum") return BlendMode::Maximum;
    throw Error("unknown blend mode '" + name + "' (use composite or maximum)");
}

const char* toString(BlendMode blend) { return blend == BlendMode::Maximum ? "maximum" : "composite"; }

std::unique_ptr<Renderer> makeRenderer(const std::string& backend, unsigned threads) {
    if (backend == "cpu") return std::make_unique<CpuRenderer>(threads);
    if (backend == "cuda") {
        // The single registration point of the CUDA backend.
#if defined(SVR_WITH_CUDA_RENDERER)
        return cuda::makeCudaRenderer();
#else
        throw Error("backend 'cuda' is not available: this build has no CUDA renderer "
                    "(configure with -DSVR_ENABLE_CUDA=ON on a machine with nvcc, or use "
                    "--backend cpu)");
#endif
    }
    throw Error("unknown render backend '" + backend + "' (use cpu or cuda)");
}

namespace {
bool finite(float v) { return std::isfinite(v); }
} // namespace

HostBuffer Renderer::allocateHost(std::size_t bytes) {
    return HostBuffer(new std::uint8_t[std::max<std::size_t>(bytes, 1)], bytes,
                      [](std::uint8_t* p) { delete[] p; });
}

RenderResult Renderer::renderImage(FrameContext& context, BrickProvider& provider, const View& view,
                                   const RenderOptions& options) {
    validate(view, "view");
    RenderResult result;
    const std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
    result.image.width = view.width;
    result.image.height = view.height;
    result.image.rgba.assign(pixels * 4, 0);
    if (options.floatImage) result.image.rgbaF.assign(pixels * 4, 0.f);
    FrameOutput output;
    output.rgba = result.image.rgba.data();
    output.rgbaF = options.floatImage ? result.image.rgbaF.data() : nullptr;
    result.stats = render(context, provider, view, options, output);
    return result;
}

RenderResult Renderer::render(BrickProvider& provider, const View& view, const RenderOptions& options) {
    std::lock_guard<std::mutex> lock(mOwnMutex);
    if (!mOwnContext) mOwnContext = makeContext();
    return renderImage(*mOwnContext, provider, view, options);
}

ValueRange cachedStoredRange(const BrickProvider& provider, Method method) {
    // Ids are never reused, so an entry never goes stale; it is a few bytes per dataset opened.
    static std::mutex mutex;
    static std::map<std::pair<std::uint64_t, int>, ValueRange> ranges;
    const auto key = std::make_pair(provider.datasetId(), int(method));
    {
        std::lock_guard<std::mutex> lock(mutex);
        auto found = ranges.find(key);
        if (found != ranges.end()) return found->second;
    }
    ValueRange range = storedValueRange(provider, method); // outside the lock: it walks level 0
    std::lock_guard<std::mutex> lock(mutex);
    return ranges.emplace(key, range).first->second;
}

void validate(const FrameOutput& output, bool deviceAllowed) {
    if (output.memory == MemoryKind::Device && !deviceAllowed)
        throw Error("this backend renders into host memory only (the output is device memory)");
    if (output.format == PixelFormat::Rgba8 && !output.rgba)
        throw Error("an RGBA output needs its pixel buffer");
    if (output.format == PixelFormat::Yuv420 &&
        (!output.planes[0] || !output.planes[1] || !output.planes[2]))
        throw Error("a YCbCr 4:2:0 output needs its three planes");
}

void validate(const View& v, const char* what) {
    validate(v.camera, what);
    if (v.width < 1 || v.height < 1 || v.width > kMaxImageSide || v.height > kMaxImageSide)
        throw fileError(what, "image size " + std::to_string(v.width) + "x" +
                                  std::to_string(v.height) + " is outside 1x1..4096x4096");
    if (!finite(v.tolerance) || v.tolerance < 0.f)
        throw fileError(what, "tolerance must be a finite number >= 0");
    const Lighting& l = v.lighting;
    for (float x : {l.ambient, l.diffuse, l.specular, l.shininess})
        if (!finite(x) || x < 0.f) throw fileError(what, "lighting terms must be finite and >= 0");
    for (float x : {v.background.r, v.background.g, v.background.b, v.background.a})
        if (!finite(x) || x < 0.f || x > 1.f)
            throw fileError(what, "background components must be in [0, 1]");
    if (v.clip) {
        for (int a = 0; a < 3; ++a)
            if (!finite(v.clipBox.lo[a]) || !finite(v.clipBox.hi[a]) ||
                !(v.clipBox.lo[a] < v.clipBox.hi[a]))
                throw fileError(what, "clip box must be finite with min < max on every axis");
    }
}

View orbitView(const VolumeInfo& volume, float azimuthDeg, float elevationDeg, float distanceScale) {
    View view;
    Vec3 extent;
    for (int a = 0; a < 3; ++a) extent[a] = float(double(volume.dims[a]) * volume.spacing[a]);
    Vec3 centre = extent * 0.5f;
    float radius = 0.5f * length(extent);
    view.camera.viewAngle = 30.f;
    // At distanceScale 1 the bounding sphere just fills the vertical field of view.
    float distance = radius / std::sin(15.f * float(M_PI) / 180.f) * 1.02f * distanceScale;
    const float az = azimuthDeg * float(M_PI) / 180.f, el = elevationDeg * float(M_PI) / 180.f;
    Vec3 dir(std::cos(el) * std::sin(az), -std::cos(el) * std::cos(az), std::sin(el));
    view.camera.focalPoint = centre;
    view.camera.position = centre + dir * distance;
    view.camera.viewUp = std::fabs(std::sin(el)) > 0.99f ? Vec3(0.f, 1.f, 0.f) : Vec3(0.f, 0.f, 1.f);
    view.camera.parallelScale = radius * distanceScale;
    view.transferFunction = presetTransferFunction(fittingPresets(volume).front());
    return view;
}

View defaultView(const VolumeInfo& volume) { return patientView(volume, PatientView::Anterior); }

std::string statsToJson(const RenderStats& s) {
    nlohmann::json j;
    j["timeMs"] = s.timeMs;
    j["cutMs"] = s.cutMs;
    j["fetchMs"] = s.fetchMs;
    j["traceMs"] = s.traceMs;
    j["tolerance"] = s.tolerance;
    j["levelHistogram"] = s.levelHistogram;
    j["cutNodes"] = s.cutNodes;
    j["leaves"] = s.leaves;
    j["bricksUsed"] = s.bricksUsed;
    j["bricksMissing"] = s.bricksMissing;
    j["bricksLoaded"] = s.bricksLoaded;
    j["cutBytes"] = s.cutBytes;
    j["bytesResident"] = s.bytesResident;
    j["bytesUploaded"] = s.bytesUploaded;
    j["bricksBroken"] = s.bricksBroken;
    if (!s.problem.empty()) j["problem"] = s.problem;
    j["cancelled"] = s.cancelled;
    j["final"] = s.final;
    return j.dump();
}

} // namespace svr
