#include "cuda/device_check.h"

#include <cstdio>

#include "cuda/cuda_check.h"
#include "octree/split_voxel.h"

namespace svr::cuda {

int deviceCount() {
    int count = 0;
    if (cudaGetDeviceCount(&count) != cudaSuccess) {
        cudaGetLastError(); // clear the sticky "no driver" state
        return 0;
    }
    return count;
}

std::string describeDevice(int device) {
    cudaDeviceProp prop{};
    SVR_CUDA_CHECK(cudaGetDeviceProperties(&prop, device));
    char text[512];
    std::snprintf(text, sizeof text, "%s, %d SMs, %.1f GiB, compute %d.%d", prop.name,
                  prop.multiProcessorCount, double(prop.totalGlobalMem) / (1024.0 * 1024 * 1024),
                  prop.major, prop.minor);
    return text;
}

namespace {

__global__ void decodePlanesKernel(const std::uint32_t* d_planes, int count, float* d_out) {
    int i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= count) return;
    Vec3 n = decodePlaneNormal(d_planes[i]);
    d_out[4 * i + 0] = n.x;
    d_out[4 * i + 1] = n.y;
    d_out[4 * i + 2] = n.z;
    d_out[4 * i + 3] = decodePlaneOffset(d_planes[i]);
}

} // namespace

std::vector<float> decodePlanesOnDevice(const std::vector<std::uint32_t>& planes) {
    const int count = int(planes.size());
    std::vector<float> out(planes.size() * 4);
    if (count == 0) return out;
    std::uint32_t* d_planes = nullptr;
    float* d_out = nullptr;
    SVR_CUDA_CHECK(cudaMalloc(&d_planes, planes.size() * sizeof(std::uint32_t)));
    try {
        SVR_CUDA_CHECK(cudaMalloc(&d_out, out.size() * sizeof(float)));
        SVR_CUDA_CHECK(cudaMemcpy(d_planes, planes.data(), planes.size() * sizeof(std::uint32_t),
                                  cudaMemcpyHostToDevice));
        decodePlanesKernel<<<(count + 255) / 256, 256>>>(d_planes, count, d_out);
        SVR_CUDA_CHECK_LAUNCH();
        SVR_CUDA_CHECK(cudaMemcpy(out.data(), d_out, out.size() * sizeof(float), cudaMemcpyDeviceToHost));
    } catch (...) {
        cudaFree(d_planes);
        cudaFree(d_out);
        throw;
    }
    cudaFree(d_planes);
    cudaFree(d_out);
    return out;
}

} // namespace svr::cuda
