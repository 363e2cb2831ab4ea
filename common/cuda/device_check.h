// What GPU is present, and a smoke check that device code and host code compute the same
// shared SVR_HOSTDEV function (the split-voxel plane decoder).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/vec.h"

namespace svr::cuda {

// Number of usable CUDA devices; 0 when there is no driver or no device (never throws).
int deviceCount();

// "NVIDIA H100 80GB HBM3, 132 SMs, 79.1 GiB, compute 9.0" for device 0.
std::string describeDevice(int device = 0);

// Decodes plane words on the GPU with the same decodePlaneNormal/decodePlaneOffset the CPU
// uses; returns normal.xyz and offset per word.
std::vector<float> decodePlanesOnDevice(const std::vector<std::uint32_t>& planes);

} // namespace svr::cuda
