// The one VolumeSource behind every reader: streams a VoxelLayout (pread for raw, zlib for gzip)
// and converts file values to stored values exactly as volume/volume_info.h says.
#pragma once

#include "readers/voxel_layout.h"
#include "volume/volume_source.h"

namespace svr {

// Checks the layout against the file before anything is allocated (dims, data size against the
// file size, gzip magic, label-only types), runs the min/max pre-pass of float data, and returns
// a source positioned at z = 0. Throws svr::Error naming the file.
VolumeSourcePtr openLayout(const VoxelLayout& layout);

} // namespace svr
