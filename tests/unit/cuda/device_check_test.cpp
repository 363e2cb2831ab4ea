#include "cuda/device_check.h"

#include <gtest/gtest.h>

#include <random>

#include "octree/split_voxel.h"

namespace svr {

// The same SVR_HOSTDEV decoder on the host and in a kernel gives the same numbers.
TEST(CudaSmoke, DeviceDecodesPlanesLikeTheHost) {
    if (cuda::deviceCount() == 0) GTEST_SKIP() << "no CUDA device on this machine";
    std::printf("device: %s\n", cuda::describeDevice().c_str());
    std::mt19937 rng(3);
    std::vector<std::uint32_t> planes(100000);
    for (auto& p : planes) p = std::uint32_t(rng());
    std::vector<float> device = cuda::decodePlanesOnDevice(planes);
    for (std::size_t i = 0; i < planes.size(); ++i) {
        Vec3 n = decodePlaneNormal(planes[i]);
        ASSERT_NEAR(device[4 * i + 0], n.x, 1e-6f);
        ASSERT_NEAR(device[4 * i + 1], n.y, 1e-6f);
        ASSERT_NEAR(device[4 * i + 2], n.z, 1e-6f);
        ASSERT_NEAR(device[4 * i + 3], decodePlaneOffset(planes[i]), 1e-6f);
    }
}

} // namespace svr
