// Macro cells: empty-space skipping inside a brick. A brick's voxels are grouped into cubes of
// kMacroCell voxels per side; each cell keeps the range of every value a ray through it can
// read (split voxels: F and B; value bricks: the cell grown by `margin` voxels, so the
// trilinear neighbours of a sample inside it are covered). Ranges depend on the payload only and
// are computed once per decoded brick; per frame the transfer function turns them into one
// occupancy byte per cell, and the core (ray_caster.h) walks the cells and skips those whose
// every value is transparent. A skipped cell contributes nothing: the picture is the one
// without skipping, up to float rounding (ray_caster.h).
#pragma once

#include <cstdint>
#include <vector>

#include "core/hostdev.h"
#include "octree/brick.h"

namespace svr {

class TransferFunction;

constexpr int kMacroCell = 2;

SVR_HOSTDEV inline int macroCellsPerEdge(int brickEdge) { return (brickEdge + kMacroCell - 1) / kMacroCell; }

// Per cell (x fastest), min in the low 16 bits and max in the high 16. A uniform brick has
// none (the cut draws it as a constant).
std::vector<std::uint32_t> macroCellRanges(const Brick& brick, int margin);

// One byte per cell, 1 where some value of its range is visible under `tf`.
void markOccupied(const std::vector<std::uint32_t>& ranges, const TransferFunction& tf,
                  std::uint8_t* out);

} // namespace svr
