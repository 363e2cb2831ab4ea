#include "dense_baseline.h"

#include "cuda/cuda_check.h"
#include "cuda/device_buffer.h"
#include "render/camera.h"
#include "render/ray_caster.h"
#include "render/geometry.h"
#include "render/shading.h"

namespace svr::bench {

namespace {

struct DenseFrame {
    Camera camera;
    cudaTextureObject_t volume;
    const TfEntry* tf;
    int tfCount;
    float tfLo, tfScale;
    Vec3 dims;       // voxels
    Vec3 invSpacing;
    float step;      // mm: half a voxel of the smallest spacing
    Lighting lighting;
    Rgba background;
    bool shaded;
    std::uint8_t* rgba8;
};

__device__ float sampleValue(const DenseFrame& f, Vec3 p) {
    // Index space: voxel centres at i + 0.5, which is where tex3D with unnormalised
    // coordinates puts texel i.
    return tex3D<float>(f.volume, p.x, p.y, p.z) * 255.f;
}

__global__ void denseKernel(DenseFrame f) {
    int x = blockIdx.x * 8 + threadIdx.x, y = blockIdx.y * 8 + threadIdx.y;
    if (x >= f.camera.width || y >= f.camera.height) return;
    Vec3 o, d;
    f.camera.ray(x, y, o, d);
    IndexRay ray = IndexRay::make(o, d, f.invSpacing);
    float t0 = 0.f, t1 = kInfinity;
    Accumulator acc;
    if (clipToBox(ray, Box{Vec3(0.f), f.dims}, t0, t1)) {
        TransferFunctionView tf{f.tf, f.tfCount, f.tfLo, f.tfScale};
        for (float t = t0 + 0.5f * f.step; t < t1; t += f.step) {
            Vec3 p = ray.at(t);
            const TfEntry& e = tf.lookup(sampleValue(f, p));
            if (!(e.sigma > 0.f)) continue;
            Vec3 color(e.r * f.lighting.ambient, e.g * f.lighting.ambient, e.b * f.lighting.ambient);
            if (f.shaded) {
                Vec3 g(sampleValue(f, p + Vec3(1, 0, 0)) - sampleValue(f, p - Vec3(1, 0, 0)),
                       sampleValue(f, p + Vec3(0, 1, 0)) - sampleValue(f, p - Vec3(0, 1, 0)),
                       sampleValue(f, p + Vec3(0, 0, 1)) - sampleValue(f, p - Vec3(0, 0, 1)));
                Vec3 w = g * f.invSpacing;
                float l = length(w);
                if (l > 1e-6f) color = shade(e, faceViewer(w / l, d), d, f.lighting);
            }
            acc.add(color, e.sigma, f.step);
            if (acc.c.a >= kTerminateAlpha) break;
        }
    }
    float rest = (1.f - acc.c.a) * f.background.a;
    float a = acc.c.a + rest;
    float inv = a > 0.f ? 1.f / a : 0.f;
    std::uint8_t* px = f.rgba8 + 4 * (std::int64_t(y) * f.camera.width + x);
    px[0] = std::uint8_t(clampf((acc.c.r + rest * f.background.r) * inv, 0.f, 1.f) * 255.f + 0.5f);
    px[1] = std::uint8_t(clampf((acc.c.g + rest * f.background.g) * inv, 0.f, 1.f) * 255.f + 0.5f);
    px[2] = std::uint8_t(clampf((acc.c.b + rest * f.background.b) * inv, 0.f, 1.f) * 255.f + 0.5f);
    px[3] = std::uint8_t(clampf(a, 0.f, 1.f) * 255.f + 0.5f);
}

} // namespace

struct DenseBaseline::Impl {
    VolumeInfo volume;
    cudaArray_t array = nullptr;
    cudaTextureObject_t texture = 0;
    cuda::DeviceBuffer<TfEntry> tf;
    cuda::DeviceBuffer<std::uint8_t> image;
    cudaEvent_t start = nullptr, end = nullptr;
};

DenseBaseline::DenseBaseline(const std::vector<std::uint8_t>& values, const VolumeInfo& volume)
    : mImpl(std::make_unique<Impl>()) {
    mImpl->volume = volume;
    cudaExtent extent = make_cudaExtent(std::size_t(volume.dims[0]), std::size_t(volume.dims[1]),
                                        std::size_t(volume.dims[2]));
    cudaChannelFormatDesc desc = cudaCreateChannelDesc<std::uint8_t>();
    SVR_CUDA_CHECK(cudaMalloc3DArray(&mImpl->array, &desc, extent));
    cudaMemcpy3DParms copy{};
    copy.srcPtr = make_cudaPitchedPtr(const_cast<std::uint8_t*>(values.data()), std::size_t(volume.dims[0]),
                                      std::size_t(volume.dims[0]), std::size_t(volume.dims[1]));
    copy.dstArray = mImpl->array;
    copy.extent = extent;
    copy.kind = cudaMemcpyHostToDevice;
    SVR_CUDA_CHECK(cudaMemcpy3D(&copy));
    cudaResourceDesc res{};
    res.resType = cudaResourceTypeArray;
    res.res.array.array = mImpl->array;
    cudaTextureDesc tex{};
    tex.addressMode[0] = tex.addressMode[1] = tex.addressMode[2] = cudaAddressModeClamp;
    tex.filterMode = cudaFilterModeLinear;
    tex.readMode = cudaReadModeNormalizedFloat;
    tex.normalizedCoords = 0;
    SVR_CUDA_CHECK(cudaCreateTextureObject(&mImpl->texture, &res, &tex, nullptr));
    SVR_CUDA_CHECK(cudaEventCreate(&mImpl->start));
    SVR_CUDA_CHECK(cudaEventCreate(&mImpl->end));
}

DenseBaseline::~DenseBaseline() {
    cudaDestroyTextureObject(mImpl->texture);
    cudaFreeArray(mImpl->array);
    cudaEventDestroy(mImpl->start);
    cudaEventDestroy(mImpl->end);
}

float DenseBaseline::render(const View& view, const TransferFunction& table, bool shaded,
                            std::vector<std::uint8_t>* image) {
    const VolumeInfo& v = mImpl->volume;
    mImpl->tf.reserve(table.entries().size());
    SVR_CUDA_CHECK(cudaMemcpy(mImpl->tf.data(), table.entries().data(),
                              table.entries().size() * sizeof(TfEntry), cudaMemcpyHostToDevice));
    const std::size_t pixels = std::size_t(view.width) * std::size_t(view.height);
    mImpl->image.reserve(pixels * 4);
    DenseFrame f;
    f.camera = Camera::make(view.camera, view.width, view.height);
    f.volume = mImpl->texture;
    TransferFunctionView tv = table.view();
    f.tf = mImpl->tf.data();
    f.tfCount = tv.count;
    f.tfLo = tv.lo;
    f.tfScale = tv.scale;
    f.dims = Vec3(float(v.dims[0]), float(v.dims[1]), float(v.dims[2]));
    Vec3 spacing(float(v.spacing[0]), float(v.spacing[1]), float(v.spacing[2]));
    f.invSpacing = Vec3(1.f) / spacing;
    f.step = 0.5f * minComponent(spacing);
    f.lighting = view.lighting;
    f.background = view.background;
    f.shaded = shaded;
    f.rgba8 = mImpl->image.data();
    dim3 block(8, 8), grid((view.width + 7) / 8, (view.height + 7) / 8);
    SVR_CUDA_CHECK(cudaEventRecord(mImpl->start));
    denseKernel<<<grid, block>>>(f);
    SVR_CUDA_CHECK_LAUNCH();
    SVR_CUDA_CHECK(cudaEventRecord(mImpl->end));
    SVR_CUDA_CHECK(cudaEventSynchronize(mImpl->end));
    float ms = 0.f;
    SVR_CUDA_CHECK(cudaEventElapsedTime(&ms, mImpl->start, mImpl->end));
    if (image) {
        image->resize(pixels * 4);
        SVR_CUDA_CHECK(cudaMemcpy(image->data(), mImpl->image.data(), pixels * 4, cudaMemcpyDeviceToHost));
    }
    return ms;
}

} // namespace svr::bench
