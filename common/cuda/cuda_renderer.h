// The CUDA backend: the same per-pixel RayCaster as the CPU backend, run in a kernel over a
// device brick pool that every session and dataset shares (bricks keyed by dataset id). Each
// session's frames run on its own stream, so frames of different sessions overlap. A frame
// pins the bricks it draws, asks for every brick its ideal cut needs; with
// RenderOptions::waitForBricks it waits for them (a final frame, as far as the pool holds
// them), otherwise it draws what is resident now, missing bricks from resident ancestors, and
// says it is not final while the loader keeps uploading in the background.
#pragma once

#include <cstdint>
#include <memory>

#include "render/renderer.h"

namespace svr::cuda {

struct CudaRendererOptions {
    // Device memory for bricks, shared by every dataset and session of the renderer: 60 % for
    // split bricks, 20 % each for nearest and linear ones (the baselines).
    std::uint64_t poolBytes = 4ull << 30;
    unsigned loaderThreads = 4;           // CPU threads that decode and upload bricks
    int device = 0;
};

// Brick budget from SVR_CUDA_POOL_MB when set. Throws CudaError when there is no usable GPU.
std::unique_ptr<Renderer> makeCudaRenderer();
std::unique_ptr<Renderer> makeCudaRenderer(const CudaRendererOptions& options);

} // namespace svr::cuda
