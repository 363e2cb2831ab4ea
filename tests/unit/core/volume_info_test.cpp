#include "volume/volume_info.h"

#include <gtest/gtest.h>

#include <limits>

#include "core/error.h"

namespace svr {

TEST(VolumeInfo, ValidateRejectsBadGrids) {
    VolumeInfo info;
    info.dims = {256, 256, 108};
    EXPECT_NO_THROW(validate(info, "x"));
    info.dims[2] = 0;
    EXPECT_THROW(validate(info, "x"), Error);
    info.dims = {65536, 65536, 65536};
    EXPECT_THROW(validate(info, "x"), Error);
    info.dims = {2, 2, 2};
    info.spacing[1] = std::numeric_limits<double>::infinity();
    EXPECT_THROW(validate(info, "x"), Error);
    info.spacing[1] = -1;
    EXPECT_THROW(validate(info, "x"), Error);
}

TEST(VolumeInfo, ParsesTypeNames) {
    EXPECT_EQ(parseVoxelType("short"), VoxelType::Int16);
    EXPECT_EQ(parseVoxelType("UINT8"), VoxelType::UInt8);
    EXPECT_THROW(parseVoxelType("complex"), Error);
    EXPECT_EQ(bytesPerVoxel(VoxelType::Float32), 4);
}

} // namespace svr
