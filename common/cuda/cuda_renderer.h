// The CUDA backend: the same per-pixel RayCaster as the CPU backend, run in a kernel over a
// device brick pool. A frame asks for every brick its ideal cut needs; with
// RenderOptions::waitForBricks it waits for them (a final frame, as far as the pool holds
// them), otherwise it draws what is resident now, missing bricks from resident ancestors, and
// says it is not final while the loader keeps uploading in the background.
#pragma once

#include <cstdint>
#include <memory>

#include "render/renderer.h"

namespace svr::cuda {

struct CudaRendererOptions {
    std::uint64_t poolBytes = 4ull << 30; // per payload kind (split bricks, value bricks)
    unsigned loaderThreads = 4;           // CPU threads that decode and upload bricks
    int device = 0;
};

// Pool size from SVR_CUDA_POOL_MB when set. Throws CudaError when there is no usable GPU.
std::unique_ptr<Renderer> makeCudaRenderer();
std::unique_ptr<Renderer> makeCudaRenderer(const CudaRendererOptions& options);

} // namespace svr::cuda
