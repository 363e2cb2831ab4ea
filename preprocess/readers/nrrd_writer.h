// Writes any VolumeSource as an NRRD file, slab by slab, holding its stored values (uint8 or
// uint16) and recording in svr_* key/value lines what NRRD fields cannot hold (kind, value
// mapping, unit, name, label names and colours), so readers/nrrd_reader.h reads it back exactly.
//
//   NRRD0004
//   type: uint16                      uint8 when storedBits is 8
//   dimension: 3
//   sizes: X Y Z
//   spacings: SX SY SZ                or, when directions are not the identity or the origin is
//                                     not zero: space: left-posterior-superior,
//                                     space directions: (..) (..) (..), space origin: (..)
//   endian: little|big                16-bit only
//   encoding: raw|gzip
//   data file: NAME.raw[.gz]          detached only
//   svr_kind:=label                   label volumes only
//   svr_rescale_slope:=S              real = S * stored + I
//   svr_rescale_intercept:=I
//   svr_unit:=HU                      when known
//   svr_name:=NAME                    when known
//   svr_label_<value>:=<name>|r,g,b,a one per known label
//   (blank line, then the voxels when attached)
#pragma once

#include <string>

#include "volume/volume_source.h"

namespace svr {

struct NrrdWriteOptions {
    bool gzip = false;
    ByteOrder order = ByteOrder::Little;
    // Header at `path` (FILE.nhdr) and the voxels beside it in FILE.raw or FILE.raw.gz.
    bool detached = false;
    bool showProgress = false;
    int gzipLevel = 6; // 1 (fast) .. 9 (small)
};

// Streams `source` from z = 0 (rewinding it first) into `path`. The file appears only when
// complete: everything goes to a temporary file beside it that is renamed on success and removed
// on error. Throws svr::Error naming the file on any failure.
void writeNrrd(VolumeSource& source, const std::string& path, const NrrdWriteOptions& options = {});

// The data file a detached header at `headerPath` points to: FILE.nhdr -> FILE.raw[.gz].
std::string detachedDataPath(const std::string& headerPath, bool gzip);

} // namespace svr
