// Where a frame can draw, per screen tile (host only): empty-space skipping in front of and
// behind what is visible, before any ray is cast.
//
// Everything a ray draws lies in a visible uniform leaf or in an occupied macro cell of a leaf
// (macro_cells.h), clipped to the leaf's box. Each such box is projected to the pixels whose
// rays can meet it (the bounding rectangle of its corners' projections, widened by a pixel), and
// every depth tile under that rectangle widens its ray-distance range [near, far] to cover the
// box: the distance from the eye to the box's nearest and farthest points (perspective), or
// their depth along the view direction (orthographic). Runs of occupied cells along x count as
// one box. A ray then walks its leaves only over
// its tile's range (ray_caster.h, trace), and a tile no box reaches is background without
// casting. The skipped stretches hold nothing, so the picture is the one without bounds, up
// to the float rounding of where a resumed walk puts its faces.
#pragma once

#include <cstdint>
#include <vector>

#include "core/thread_pool.h"
#include "render/camera.h"
#include "render/cut.h"
#include "render/geometry.h"

namespace svr {

struct RenderFrame;

constexpr int kDepthTile = 4; // pixels per side of a depth tile

// Per tile, also the leaves that can draw in it (those with a box under it), in the order the
// tree walk meets them (ray_caster.h, traceLeaves) when every ray of the tile has the same
// direction signs; where they differ, or an axis is near zero, the rays walk the tree.
struct DepthBounds {
    int tilesX = 0, tilesY = 0;
    std::vector<float> nearest, farthest; // per tile (x fastest); nearest > farthest: nothing
    std::vector<std::int32_t> listStart;  // per tile and one more: where its leaves start
    std::vector<std::int32_t> leaves;     // node indices, tile after tile
    std::vector<std::uint8_t> ordered;    // per tile: 1 where its list is in walk order

    // The ray-distance range of pixel (x, y)'s tile.
    bool any(int x, int y) const { return nearest[index(x, y)] <= farthest[index(x, y)]; }
    float near(int x, int y) const { return nearest[index(x, y)]; }
    float far(int x, int y) const { return farthest[index(x, y)]; }
    // Pixel (x, y)'s tile's leaves in walk order, or null where its rays walk the tree.
    const std::int32_t* leavesOf(int x, int y, int& count) const {
        const int i = index(x, y);
        count = listStart[std::size_t(i) + 1] - listStart[std::size_t(i)];
        return ordered[std::size_t(i)] ? leaves.data() + listStart[std::size_t(i)] : nullptr;
    }
    int index(int x, int y) const { return (y / kDepthTile) * tilesX + x / kDepthTile; }
};

// The bounds of `frame` (its camera, transfer function, brick edge and occupancy table, which
// must be set) over `cut`, with a margin for the rounding of the walk's own distances; the
// leaves shared out over `pool`.
DepthBounds depthBounds(const Cut& cut, const RenderFrame& frame, Vec3 spacing, ThreadPool& pool);

} // namespace svr
