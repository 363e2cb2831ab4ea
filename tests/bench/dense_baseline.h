// The baseline a user would write instead of svr: the full-resolution volume in one 3-D
// texture with hardware trilinear filtering, sampled at half-voxel steps along each ray with
// the same camera, transfer function table, opacity correction, gradient shading (central
// differences in the texture) and early termination as svr's linear method; no octree, no
// empty-space skipping.
#pragma once

#include <cstdint>
#include <memory>
#include <vector>

#include "render/renderer.h"
#include "render/transfer_function.h"

namespace svr::bench {

class DenseBaseline {
public:
    // `values`: stored values, x fastest, dims[0]*dims[1]*dims[2] of them; 8-bit data only.
    DenseBaseline(const std::vector<std::uint8_t>& values, const VolumeInfo& volume);
    ~DenseBaseline();

    // Renders `view` with `tf` (built for the same dataset range); returns the kernel time in
    // ms (CUDA events). With `image`, copies the RGBA8 result there.
    float render(const View& view, const TransferFunction& tf, bool shaded,
                 std::vector<std::uint8_t>* image = nullptr);

private:
    struct Impl;
    std::unique_ptr<Impl> mImpl;
};

} // namespace svr::bench
