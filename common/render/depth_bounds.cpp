#include "render/depth_bounds.h"

#include <algorithm>
#include <cmath>

#include "render/macro_cells.h"
#include "render/ray_caster.h"

namespace svr {

namespace {

// Pixels [x0, x1) x [y0, y1).
struct PixelRect {
    int x0, y0, x1, y1;
};

// The camera's projection of boxes, corner sums taken per axis: a box's 8 corners cost 18
// products instead of 72.
struct BoxProjector {
    const Camera& camera;
    Vec3 spacing;
    float rightScale, upScale; // 1 / |right|^2 and 1 / |up|^2

    BoxProjector(const Camera& c, Vec3 s)
        : camera(c), spacing(s), rightScale(1.f / dot(c.right, c.right)),
          upScale(1.f / dot(c.up, c.up)) {}

    // The pixels whose rays can meet `box` (the bounding rectangle of the projection, a pixel
    // wider on each side), and the ray distances [near, far]
    // its points can have: from the eye (perspective) or from the image plane through it
    // (orthographic). False when no pixel can meet it.
    bool project(const Box& box, PixelRect& rect, float& near, float& far) const {
        const Vec3 lo = box.lo * spacing - camera.eye, hi = box.hi * spacing - camera.eye;
        float r[2][3], u[2][3], f[2][3];
        for (int a = 0; a < 3; ++a) {
            r[0][a] = camera.right[a] * lo[a];
            r[1][a] = camera.right[a] * hi[a];
            u[0][a] = camera.up[a] * lo[a];
            u[1][a] = camera.up[a] * hi[a];
            f[0][a] = camera.forward[a] * lo[a];
            f[1][a] = camera.forward[a] * hi[a];
        }
        // Per corner its sums along right, up and forward (depth); perspective keeps the part
        // of the box more than kNearPlane in front of the eye: its corners there and where its
        // edges cross that plane (a ray meets nothing of it closer than that to the eye, but for
        // a sliver under kNearPlane long).
        constexpr float kNearPlane = 1e-3f;
        float rs[8], us[8], fs[8];
        bool anyFront = camera.parallel, anyBehind = false;
        for (int corner = 0; corner < 8; ++corner) {
            const int i = corner & 1, j = (corner >> 1) & 1, k = (corner >> 2) & 1;
            rs[corner] = r[i][0] + r[j][1] + r[k][2];
            us[corner] = u[i][0] + u[j][1] + u[k][2];
            fs[corner] = f[i][0] + f[j][1] + f[k][2];
            if (camera.parallel) continue;
            if (fs[corner] > kNearPlane)
                anyFront = true;
            else
                anyBehind = true;
        }
        if (!anyFront) return false; // behind the eye: no ray meets it
        float xMin = kInfinity, xMax = -kInfinity, yMin = kInfinity, yMax = -kInfinity;
        auto addPoint = [&](float right, float up, float depth) {
            const float inv = 1.f / depth;
            const float x = right * rightScale * inv, y = up * upScale * inv;
            xMin = std::min(xMin, x);
            xMax = std::max(xMax, x);
            yMin = std::min(yMin, y);
            yMax = std::max(yMax, y);
        };
        for (int corner = 0; corner < 8; ++corner)
            if (camera.parallel || fs[corner] > kNearPlane)
                addPoint(rs[corner], us[corner], camera.parallel ? 1.f : fs[corner]);
        if (anyBehind)
            for (int a = 0; a < 8; ++a)
                for (int bit = 1; bit < 8; bit <<= 1) {
                    if (a & bit) continue;
                    const int b = a | bit; // the edge from corner a to corner b
                    if ((fs[a] > kNearPlane) == (fs[b] > kNearPlane)) continue;
                    const float t = (kNearPlane - fs[a]) / (fs[b] - fs[a]);
                    addPoint(rs[a] + t * (rs[b] - rs[a]), us[a] + t * (us[b] - us[a]), kNearPlane);
                }
        const int width = camera.width, height = camera.height;
        // Camera::project's pixel position, then widened by a pixel on each side.
        auto px = [&](float v) { return (v + 1.f) * 0.5f * float(width) - 0.5f; };
        auto py = [&](float v) { return (1.f - v) * 0.5f * float(height) - 0.5f; };
        auto clampTo = [](float v, int top) { return int(std::min(std::max(v, 0.f), float(top))); };
        rect = PixelRect{clampTo(std::floor(px(xMin)) - 1.f, width),
                         clampTo(std::floor(py(yMax)) - 1.f, height),
                         clampTo(std::ceil(px(xMax)) + 2.f, width),
                         clampTo(std::ceil(py(yMin)) + 2.f, height)};
        if (rect.x0 >= rect.x1 || rect.y0 >= rect.y1) return false;
        if (camera.parallel) {
            near = far = 0.f;
            for (int a = 0; a < 3; ++a) {
                near += std::min(f[0][a], f[1][a]);
                far += std::max(f[0][a], f[1][a]);
            }
        } else {
            float nearSq = 0.f, farSq = 0.f;
            for (int a = 0; a < 3; ++a) {
                const float gap = std::max({lo[a], 0.f, -hi[a]}); // the eye's distance to the slab
                const float reach = std::max(std::fabs(lo[a]), std::fabs(hi[a]));
                nearSq += gap * gap;
                farSq += reach * reach;
            }
            near = std::sqrt(nearSq);
            far = std::sqrt(farSq);
        }
        return true;
    }
};

struct Accumulate {
    const BoxProjector& projector;
    DepthBounds& bounds;
    std::vector<std::int32_t> lastLeaf;                  // per tile: the last leaf listed
    std::vector<std::pair<std::int32_t, std::int32_t>> listed; // (tile, leaf)
    std::int32_t leaf = -1;                              // the leaf whose boxes are added

    void add(const Box& box) {
        PixelRect r;
        float near, far;
        if (!projector.project(box, r, near, far)) return;
        // The walk's own distances round differently from these: a margin well under a voxel.
        near -= 1e-3f + 1e-4f * std::fabs(near);
        far += 1e-3f + 1e-4f * std::fabs(far);
        for (int ty = r.y0 / kDepthTile; ty <= (r.y1 - 1) / kDepthTile; ++ty)
            for (int tx = r.x0 / kDepthTile; tx <= (r.x1 - 1) / kDepthTile; ++tx) {
                const std::size_t i = std::size_t(ty) * std::size_t(bounds.tilesX) + std::size_t(tx);
                bounds.nearest[i] = std::min(bounds.nearest[i], near);
                bounds.farthest[i] = std::max(bounds.farthest[i], far);
                if (lastLeaf[i] != leaf) {
                    lastLeaf[i] = leaf;
                    listed.emplace_back(std::int32_t(i), leaf);
                }
            }
    }
};

// Per direction sign mask (bit a: d[a] < 0), each leaf's place in the tree walk's order
// (ray_caster.h, trace: children in the order `order ^ mask`).
std::vector<std::int32_t> walkRanks(const Cut& cut) {
    const std::size_t count = cut.nodes.size();
    std::vector<std::int32_t> rank(8 * count, -1);
    if (count == 0) return rank;
    std::vector<std::int32_t> stack;
    for (int mask = 0; mask < 8; ++mask) {
        std::int32_t next = 0;
        stack.assign(1, 0);
        while (!stack.empty()) {
            const std::int32_t index = stack.back();
            stack.pop_back();
            const CutNode& n = cut.nodes[std::size_t(index)];
            if (n.leaf) {
                rank[std::size_t(mask) * count + std::size_t(index)] = next++;
                continue;
            }
            for (int order = 7; order >= 0; --order)
                if (n.child[order ^ mask] >= 0) stack.push_back(n.child[order ^ mask]);
        }
    }
    return rank;
}

// The direction sign mask every ray of the pixel rectangle [x0, x1) x [y0, y1) shares, or -1.
// A direction is linear in the pixel position before it is normalised, so the corner pixels'
// rays decide; components near zero count as no sign (the core may take them as zero).
int sharedSigns(const Camera& camera, int x0, int y0, int x1, int y1) {
    int mask = -1;
    for (int corner = 0; corner < 4; ++corner) {
        Vec3 o, d;
        camera.ray(corner & 1 ? x1 - 1 : x0, corner & 2 ? y1 - 1 : y0, o, d);
        int m = 0;
        for (int a = 0; a < 3; ++a) {
            if (std::fabs(d[a]) < 1e-6f) return -1;
            if (d[a] < 0.f) m |= 1 << a;
        }
        if (mask >= 0 && m != mask) return -1;
        mask = m;
    }
    return mask;
}

DepthBounds emptyBounds(const Camera& camera) {
    DepthBounds bounds;
    bounds.tilesX = (camera.width + kDepthTile - 1) / kDepthTile;
    bounds.tilesY = (camera.height + kDepthTile - 1) / kDepthTile;
    const std::size_t tiles = std::size_t(bounds.tilesX) * std::size_t(bounds.tilesY);
    bounds.nearest.assign(tiles, kInfinity);
    bounds.farthest.assign(tiles, -kInfinity);
    return bounds;
}

// One leaf's boxes: the whole leaf when it is a visible uniform one; else its occupied macro
// cells that overlap its box (the cells the walk in ray_caster.h visits, VoxelDda::init with
// the macro cell's scale), each run of them along x as one box.
void addLeaf(const Cut& cut, std::int32_t index, const RenderFrame& frame, Accumulate& accumulate) {
    const CutNode& n = cut.nodes[std::size_t(index)];
    accumulate.leaf = index;
    const Box leafBox{n.lo, n.hi};
    if (n.slot < 0) {
        if (frame.tf.lookup(float(n.uniformValue)).sigma > 0.f) accumulate.add(leafBox);
        return;
    }
    const int cells = macroCellsPerEdge(frame.brickEdge);
    const std::uint8_t* occupied =
        frame.occupancy + std::size_t(n.slot) * std::size_t(cells) * cells * cells;
    const float size = n.cellSize * float(kMacroCell);
    int lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
        lo[a] = std::max(0, int(std::floor((n.lo[a] - n.gridOrigin[a]) / size)));
        hi[a] = std::min(cells, int(std::ceil((n.hi[a] - n.gridOrigin[a]) / size)));
    }
    for (int k = lo[2]; k < hi[2]; ++k)
        for (int j = lo[1]; j < hi[1]; ++j) {
            const std::uint8_t* row = occupied + (std::size_t(k) * cells + std::size_t(j)) * cells;
            for (int i = lo[0]; i < hi[0]; ++i) {
                if (!row[i]) continue;
                int end = i + 1;
                while (end < hi[0] && row[end]) ++end;
                const Vec3 runLo = n.gridOrigin + Vec3(float(i), float(j), float(k)) * size;
                const Vec3 runHi = n.gridOrigin + Vec3(float(end), float(j + 1), float(k + 1)) * size;
                const Box run = intersect(Box{runLo, runHi}, leafBox);
                if (!run.empty()) accumulate.add(run);
                i = end;
            }
        }
}

} // namespace

DepthBounds depthBounds(const Cut& cut, const RenderFrame& frame, Vec3 spacing, ThreadPool& pool) {
    const BoxProjector projector(frame.camera, spacing);
    std::vector<std::int32_t> leafNodes;
    for (std::size_t i = 0; i < cut.nodes.size(); ++i)
        if (cut.nodes[i].leaf) leafNodes.push_back(std::int32_t(i));
    DepthBounds bounds = emptyBounds(frame.camera);
    const std::size_t tiles = bounds.nearest.size();
    // Each part bounds every parts-th leaf; the parts' ranges and lists are then joined. A part
    // holds a whole image of tiles, so a few of them are enough (a large pool would spend more on
    // clearing and joining them than it shares).
    constexpr std::int64_t kMaxParts = 4;
    const std::int64_t parts =
        std::min<std::int64_t>({std::int64_t(pool.size()), std::int64_t(leafNodes.size()), kMaxParts});
    std::vector<DepthBounds> partial(std::size_t(std::max<std::int64_t>(parts, 1)), bounds);
    std::vector<std::vector<std::pair<std::int32_t, std::int32_t>>> listed(partial.size());
    pool.parallelFor(parts, [&](std::int64_t part) {
        Accumulate accumulate{projector, partial[std::size_t(part)], std::vector<std::int32_t>(tiles, -1), {}};
        for (std::size_t i = std::size_t(part); i < leafNodes.size(); i += std::size_t(parts))
            addLeaf(cut, leafNodes[i], frame, accumulate);
        listed[std::size_t(part)].swap(accumulate.listed);
    }, 1);
    bounds.listStart.assign(tiles + 1, 0);
    for (std::size_t p = 0; p < partial.size(); ++p) {
        for (std::size_t i = 0; i < tiles; ++i) {
            bounds.nearest[i] = std::min(bounds.nearest[i], partial[p].nearest[i]);
            bounds.farthest[i] = std::max(bounds.farthest[i], partial[p].farthest[i]);
        }
        for (const auto& entry : listed[p]) ++bounds.listStart[std::size_t(entry.first) + 1];
    }
    for (std::size_t i = 0; i < tiles; ++i) bounds.listStart[i + 1] += bounds.listStart[i];
    bounds.leaves.resize(std::size_t(bounds.listStart[tiles]));
    std::vector<std::int32_t> fill(bounds.listStart.begin(), bounds.listStart.end() - 1);
    for (const auto& part : listed)
        for (const auto& entry : part)
            bounds.leaves[std::size_t(fill[std::size_t(entry.first)]++)] = entry.second;

    // Each tile's list in walk order, where its rays share their direction signs.
    const std::vector<std::int32_t> rank = walkRanks(cut);
    const std::size_t nodes = cut.nodes.size();
    bounds.ordered.assign(tiles, 0);
    // Orthographic rays share one direction: its signs exactly as the core takes them.
    const int parallelSigns =
        IndexRay::make(frame.camera.eye, frame.camera.forward, frame.invSpacing).signMask;
    for (int ty = 0; ty < bounds.tilesY; ++ty)
        for (int tx = 0; tx < bounds.tilesX; ++tx) {
            const std::size_t i = std::size_t(ty) * std::size_t(bounds.tilesX) + std::size_t(tx);
            if (bounds.listStart[i] == bounds.listStart[i + 1]) continue;
            const int mask =
                frame.camera.parallel
                    ? parallelSigns
                    : sharedSigns(frame.camera, tx * kDepthTile, ty * kDepthTile,
                                  std::min((tx + 1) * kDepthTile, frame.camera.width),
                                  std::min((ty + 1) * kDepthTile, frame.camera.height));
            if (mask < 0) continue;
            const std::int32_t* order = rank.data() + std::size_t(mask) * nodes;
            std::sort(bounds.leaves.begin() + bounds.listStart[i],
                      bounds.leaves.begin() + bounds.listStart[i + 1],
                      [order](std::int32_t a, std::int32_t b) {
                          return order[std::size_t(a)] < order[std::size_t(b)];
                      });
            bounds.ordered[i] = 1;
        }
    return bounds;
}

} // namespace svr
