// The per-pixel ray caster shared by the CPU backend and the CUDA kernels: one trivially
// copyable RenderFrame of plain pointers and sizes, and a functor that renders pixel i.
//
// Traversal: the flat cut (cut.h) front to back with a fixed-size stack (children pushed in the
// order of the ray direction's sign octant); in each leaf an Amanatides-Woo DDA over the voxels
// of the leaf's data grid (its own brick or an ancestor's), clipped to the leaf box. Methods:
//   split    uniform voxel: one colour over [t_in, t_out], shaded with the gradient normal its
//            plane word carries (store/uniform_normals.h), ambient only without one; split
//            voxel: the plane cuts the segment at t_plane, the material the ray starts in comes
//            first (n.d <= 0: F first), both shaded with the plane normal turned to the viewer;
//            t_plane outside -> one; with an edge band (splitEdgeHalf) a third segment around
//            t_plane at the value half way through the band (docs/ARCHITECTURE.md, "Split edges").
//   nearest  piecewise constant voxels, gradient shading from central differences (across brick
//            borders where the brick has an apron, as the store serves it).
//   linear   trilinear samples at half-voxel steps of the data level (a quarter for the
//            evaluation's reference), each integrated over its exact share of the segment
//            (opacity correction), gradient of the trilinear cell; with `jitter` each pixel's
//            samples sit at its own depth within their steps (pixelJitter), else mid-step.
// Constant segments are integrated exactly (shading.h); composited rays stop at alpha >= 0.99.
// Maximum intensity projection (BlendMode::Maximum): every place that would composite a segment
// takes its value instead (split: the sides of the plane the segment crosses; linear: each
// sample), values the transfer function makes transparent and slivers (put) not counted; the
// pixel is the largest value's colour with the opacity the transfer function gives it per unit
// length, unshaded.
// Empty space inside a brick: with an occupancy table (macro_cells.h) a leaf is first walked in
// macro cells of kMacroCell voxels, and only the stretches through occupied cells are drawn,
// consecutive ones as one stretch. Linear keeps the leaf's own sample grid, so a stretch takes
// exactly the samples that fall in it; a resumed voxel walk meets every face where the whole
// walk does (VoxelDda::nextFace), so the picture is the one without the table (docs/
// ARCHITECTURE.md, "Empty space on the CPU"). Host only: the CUDA backend passes no table.
//
// Output: rgba8 gets the colour composited over the background with straight alpha; rgbaF
// (optional) gets the premultiplied accumulation before the background, for evaluation.
#pragma once

#include <cstdint>

#include "core/hostdev.h"
#include "core/vec.h"
#include "octree/brick_key.h"
#include "octree/split_voxel.h"
#include "render/camera.h"
#include "render/cut_node.h"
#include "render/geometry.h"
#include "render/macro_cells.h"
#include "render/shading.h"
#include "render/transfer_function.h"

namespace svr {

constexpr int kTraversalStack = 8 * 20; // 7 siblings per level of kMaxLevels, plus the root
constexpr float kTerminateAlpha = 0.99f;

struct RenderFrame {
    Camera camera;
    TransferFunctionView tf;
    Lighting lighting;
    SpecularTable specular; // host: the lighting's specular term as a table (shading.h)
    Method method = Method::Split;
    BlendMode blend = BlendMode::Composite;
    const CutNode* nodes = nullptr;
    int nodeCount = 0;
    // Brick slot -> payload (cut.h slots). Split bricks for Method::Split, value bricks
    // (with `apron` voxels on each side) for Nearest and Linear.
    const SplitVoxel* const* splitBricks = nullptr;
    const std::uint16_t* const* valueBricks = nullptr;
    int brickEdge = 32;
    int apron = 0;
    // Per slot, macroCellsPerEdge(brickEdge)^3 bytes (x fastest): 0 where every value the cell
    // can produce is transparent. Null: no skipping inside bricks.
    const std::uint8_t* occupancy = nullptr;
    Vec3 invSpacing{1.f, 1.f, 1.f};
    float minSpacing = 1.f;
    Rgba background;
    float terminateAlpha = kTerminateAlpha;
    // Linear: samples this many data voxels apart (0.5; the evaluation's reference 0.25), and
    // whether each pixel's samples sit at its own offset within their steps (pixelJitter)
    // instead of at the steps' middles.
    float linearStep = 0.5f;
    bool jitter = false;
    // Linear: each sample's transfer function averaged over the values its step passes
    // (TransferFunctionView::average, from tf.integral) instead of read at the sample.
    bool preintegrate = false;
    // Split: half the width of a split plane's edge band, level-0 voxels (RenderOptions::
    // splitEdgeWidth); 0: a sharp step.
    float splitEdgeHalf = 0.f;
    std::uint8_t* rgba8 = nullptr; // width * height * 4, may be null
    float* rgbaF = nullptr;        // width * height * 4, may be null
};

// A voxel walk over one leaf: yields (cell, t_in, t_out) in order, forward only. With
// `scale` > 1 the cells are cubes of that many data voxels (macro cells, edge = cells per side).
struct VoxelDda {
    int cell[3];
    int step[3];
    int lo[3], hi[3]; // cell range of the leaf box in the data grid, hi exclusive
    float t, tEnd;
    float tMax[3];    // t of the next face crossing per axis (kInfinity on zero axes)
    // Face i of axis a is crossed at faceT0[a] + i * faceDt[a] (nextFace).
    float faceT0[3], faceDt[3];
    bool done;

    SVR_HOSTDEV void init(const IndexRay& ray, const CutNode& n, int edge, float t0, float t1,
                          int scale = 1) {
        const Vec3 origin = n.gridOrigin;    // data grid origin, level-0 index space
        const float size = n.cellSize * float(scale); // data voxel side, level-0 voxels
        t = t0;
        tEnd = t1;
        done = false;
        float inv = 1.f / size;
        Vec3 p = ray.at(t0);
        for (int a = 0; a < 3; ++a) {
            int l = floorToInt((n.lo[a] - origin[a]) * inv);
            int h = ceilToInt((n.hi[a] - origin[a]) * inv);
            lo[a] = l < 0 ? 0 : l;
            hi[a] = h > edge ? edge : h;
            float pa = ray.zeroAxis(a) ? ray.o[a] : p[a];
            int c = floorToInt((pa - origin[a]) * inv);
            cell[a] = c < lo[a] ? lo[a] : (c >= hi[a] ? hi[a] - 1 : c);
            step[a] = ray.zeroAxis(a) ? 0 : ((ray.signMask >> a) & 1 ? -1 : 1);
            faceT0[a] = (origin[a] - ray.o[a]) * ray.invD[a];
            faceDt[a] = size * ray.invD[a];
            tMax[a] = step[a] == 0 ? kInfinity : nextFace(a);
        }
        if (lo[0] >= hi[0] || lo[1] >= hi[1] || lo[2] >= hi[2]) done = true;
    }

    // Where the ray leaves the current cell through its face on axis `a`. Every face is
    // computed from its index, never summed from the previous one, so a walk started part-way
    // along the ray (after skipped macro cells) meets each face at the very t of the walk from
    // the leaf's entry; and a walk in cells of 2 voxels meets its faces where the voxel walk
    // does (faceDt doubles, and a power of two scales a product exactly).
    SVR_HOSTDEV float nextFace(int a) const {
        return faceT0[a] + float(cell[a] + (step[a] > 0 ? 1 : 0)) * faceDt[a];
    }

    // Next voxel with a non-empty segment; false when the leaf is finished. Arrays are indexed
    // with constants only (branches pick the axis), so on the GPU the walk stays in registers.
    SVR_HOSTDEV bool next(const IndexRay&, int* outCell, float& ta, float& tb) {
        while (!done) {
            // The nearest face crossing (the leaf's own end stays the exact box crossing, so
            // leaves still meet without gaps or overlaps).
            int axis = tMax[0] < tMax[1] ? (tMax[0] < tMax[2] ? 0 : 2) : (tMax[1] < tMax[2] ? 1 : 2);
            float tn = axis == 0 ? tMax[0] : (axis == 1 ? tMax[1] : tMax[2]);
            if (!(tn < tEnd)) {
                tn = tEnd;
                axis = -1;
            }
            ta = t;
            tb = tn > t ? tn : t;
            outCell[0] = cell[0];
            outCell[1] = cell[1];
            outCell[2] = cell[2];
            t = tb;
            if (axis == 0) {
                cell[0] += step[0];
                tMax[0] = nextFace(0);
                done = cell[0] < lo[0] || cell[0] >= hi[0];
            } else if (axis == 1) {
                cell[1] += step[1];
                tMax[1] = nextFace(1);
                done = cell[1] < lo[1] || cell[1] >= hi[1];
            } else if (axis == 2) {
                cell[2] += step[2];
                tMax[2] = nextFace(2);
                done = cell[2] < lo[2] || cell[2] >= hi[2];
            } else {
                done = true;
            }
            if (tb > ta) return true;
        }
        return false;
    }
};

struct RayCaster {
    RenderFrame f;

    // Pixel `pixel`'s ray, drawn over the ray distances [near, far] only (the host's depth
    // bounds, depth_bounds.h: nothing is drawn outside them).
    SVR_HOSTDEV void operator()(int pixel, float near = 0.f, float far = kInfinity) const {
        int x = pixel % f.camera.width, y = pixel / f.camera.width;
        Vec3 o, d;
        f.camera.ray(x, y, o, d);
        Rgba c = trace(o, d, f.jitter ? pixelJitter(x, y) : 0.5f, near, far);
        write(pixel, c);
    }

    // The same from a list of leaves instead of the tree (traceLeaves).
    SVR_HOSTDEV void operator()(int pixel, float near, float far, const std::int32_t* leaves,
                                int leafCount) const {
        int x = pixel % f.camera.width, y = pixel / f.camera.width;
        Vec3 o, d;
        f.camera.ray(x, y, o, d);
        Rgba c = traceLeaves(o, d, f.jitter ? pixelJitter(x, y) : 0.5f, near, far, leaves,
                             leafCount);
        write(pixel, c);
    }

    // A fraction in [0, 1) per pixel, the same on every backend (integer hashing, and a 24-bit
    // integer converts to float exactly): where the pixel's linear samples sit within their
    // steps. Neighbouring pixels sample at unrelated depths, so the bands that equal depths
    // draw across a surface (wood grain) become fine noise.
    SVR_HOSTDEV static float pixelJitter(int x, int y) {
        std::uint32_t h = std::uint32_t(x) * 0x8da6b343u ^ std::uint32_t(y) * 0xd8163841u;
        h ^= h >> 16;
        h *= 0x7feb352du;
        h ^= h >> 15;
        h *= 0x846ca68bu;
        h ^= h >> 16;
        return float(h >> 8) * (1.f / 16777216.f);
    }

    SVR_HOSTDEV void write(int pixel, Rgba c) const {
        if (f.rgbaF) {
            float* p = f.rgbaF + 4 * std::int64_t(pixel);
            p[0] = c.r;
            p[1] = c.g;
            p[2] = c.b;
            p[3] = c.a;
        }
        if (f.rgba8) toRgba8(c, f.rgba8 + 4 * std::int64_t(pixel));
    }

    // `c` composited over the background, straight alpha, 8 bits a channel.
    SVR_HOSTDEV void toRgba8(Rgba c, std::uint8_t* p) const {
        float rest = (1.f - c.a) * f.background.a;
        float a = c.a + rest;
        float r = c.r + rest * f.background.r, g = c.g + rest * f.background.g,
              b = c.b + rest * f.background.b;
        float inv = a > 0.f ? 1.f / a : 0.f;
        p[0] = toByte(r * inv);
        p[1] = toByte(g * inv);
        p[2] = toByte(b * inv);
        p[3] = toByte(a);
    }

    SVR_HOSTDEV static std::uint8_t toByte(float v) {
        return std::uint8_t(clampf(v, 0.f, 1.f) * 255.f + 0.5f);
    }

    // The premultiplied colour along one world ray (unit dir), before the background; linear
    // samples at `sampleOffset` (0..1) of their steps. Leaves are walked over [near, far] only,
    // each keeping its own segment's sample grid, and uniform leaves whole.
    SVR_HOSTDEV Rgba trace(Vec3 worldOrigin, Vec3 worldDir, float sampleOffset = 0.5f,
                           float near = 0.f, float far = kInfinity) const {
        Accumulator acc;
        if (f.nodeCount <= 0) return acc.c;
        IndexRay ray = IndexRay::make(worldOrigin, worldDir, f.invSpacing);
        int stack[kTraversalStack];
        int sp = 0;
        stack[sp++] = 0;
        while (sp > 0) {
            const CutNode& n = f.nodes[stack[--sp]];
            float t0 = 0.f, t1 = kInfinity;
            if (!clipToBox(ray, Box{n.lo, n.hi}, t0, t1)) continue;
            if (t1 < near || t0 > far) continue;
            if (n.leaf) {
                leaf(n, ray, worldDir, t0, t1, near, far, sampleOffset, acc);
                if (acc.c.a >= f.terminateAlpha) break;
                continue;
            }
            for (int order = 7; order >= 0; --order) {
                int c = n.child[order ^ ray.signMask];
                if (c >= 0 && sp < kTraversalStack) stack[sp++] = c;
            }
        }
        if (f.blend == BlendMode::Maximum) return maximumColour(acc);
        return acc.c;
    }

    // trace() over `leaves` (node indices) instead of the tree: a list that holds every leaf
    // the ray can draw from, in the order the tree walk meets them for the ray's direction signs
    // (the host's depth tiles, depth_bounds.h). The leaves are drawn as trace() draws them.
    SVR_HOSTDEV Rgba traceLeaves(Vec3 worldOrigin, Vec3 worldDir, float sampleOffset, float near,
                                 float far, const std::int32_t* leaves, int leafCount) const {
        Accumulator acc;
        IndexRay ray = IndexRay::make(worldOrigin, worldDir, f.invSpacing);
        for (int i = 0; i < leafCount; ++i) {
            const CutNode& n = f.nodes[leaves[i]];
            float t0 = 0.f, t1 = kInfinity;
            if (!clipToBox(ray, Box{n.lo, n.hi}, t0, t1)) continue;
            if (t1 < near || t0 > far) continue;
            leaf(n, ray, worldDir, t0, t1, near, far, sampleOffset, acc);
            if (acc.c.a >= f.terminateAlpha) break;
        }
        if (f.blend == BlendMode::Maximum) return maximumColour(acc);
        return acc.c;
    }

    SVR_HOSTDEV Rgba maximumColour(const Accumulator& acc) const {
        if (acc.maxValue < 0.f) return Rgba{};
        const TfEntry& e = f.tf.lookup(acc.maxValue);
        const float a = absorbed(e.sigma * f.minSpacing); // the TF's opacity (per smallest side)
        return Rgba{e.r * a, e.g * a, e.b * a, a};
    }

    // One constant segment: composited, or its value taken for the maximum. A segment under
    // kSliver of the smallest voxel side does not count for the maximum: float rounding makes and
    // unmakes such slivers where a ray passes a voxel's edge, and one would count its whole value.
    static constexpr float kSliver = 1e-4f;
    SVR_HOSTDEV void put(Accumulator& acc, Vec3 color, float sigma, float dt, float value) const {
        if (f.blend == BlendMode::Maximum) {
            if (dt > kSliver * f.minSpacing) acc.take(value, sigma, dt);
        } else {
            acc.add(color, sigma, dt);
        }
    }

    SVR_HOSTDEV void leaf(const CutNode& n, const IndexRay& ray, Vec3 dir, float t0, float t1,
                          float near, float far, float sampleOffset, Accumulator& acc) const {
        if (n.slot < 0) {
            const TfEntry& e = f.tf.lookup(float(n.uniformValue));
            put(acc, ambientOnly(e, f.lighting), e.sigma, t1 - t0, float(n.uniformValue));
            return;
        }
        // The CUDA backend builds no occupancy table: the walk in macro cells is host code only,
        // so the kernel does not carry a second walk's registers it would never use.
#if SVR_ON_DEVICE
        span(n, ray, dir, t0, t1, t0, t1, sampleOffset, acc);
#else
        if (!f.occupancy) {
            span(n, ray, dir, t0, t1, t0, t1, sampleOffset, acc);
            return;
        }
        const int cells = macroCellsPerEdge(f.brickEdge);
        const std::uint8_t* occupied =
            f.occupancy + std::int64_t(n.slot) * std::int64_t(cells * cells * cells);
        VoxelDda walk;
        walk.init(ray, n, cells, maxf(t0, near), minf(t1, far), kMacroCell);
        int c[3];
        float ta, tb, runStart = 0.f, runEnd = 0.f;
        bool run = false;
        while (walk.next(ray, c, ta, tb)) {
            if (occupied[(c[2] * cells + c[1]) * cells + c[0]]) {
                if (!run) runStart = ta;
                runEnd = tb;
                run = true;
            } else if (run) {
                span(n, ray, dir, t0, t1, runStart, runEnd, sampleOffset, acc);
                if (acc.c.a >= f.terminateAlpha) return;
                run = false;
            }
        }
        // A run still open holds the leaf's last cells: to the walk's end, not to the last face
        // its summed steps put there (which can fall a rounding short of the leaf's exit).
        if (run) span(n, ray, dir, t0, t1, runStart, walk.tEnd, sampleOffset, acc);
#endif
    }

    // The leaf's data over [ta, tb], a stretch of its segment [t0, t1].
    SVR_HOSTDEV void span(const CutNode& n, const IndexRay& ray, Vec3 dir, float t0, float t1,
                          float ta, float tb, float sampleOffset, Accumulator& acc) const {
        if (f.method == Method::Split)
            splitSpan(n, ray, dir, ta, tb, acc);
        else if (f.method == Method::Nearest)
            nearestSpan(n, ray, dir, ta, tb, acc);
        else
            linearSpan(n, ray, dir, t0, t1, ta, tb, sampleOffset, acc);
    }

    SVR_HOSTDEV int voxelIndex(int i, int j, int k) const {
        int s = f.brickEdge + 2 * f.apron;
        return ((k + f.apron) * s + (j + f.apron)) * s + (i + f.apron);
    }

    SVR_HOSTDEV void splitSpan(const CutNode& n, const IndexRay& ray, Vec3 dir, float t0,
                               float t1, Accumulator& acc) const {
        const SplitVoxel* voxels = f.splitBricks[n.slot];
        VoxelDda dda;
        dda.init(ray, n, f.brickEdge, t0, t1);
        int cell[3];
        float ta, tb;
        while (dda.next(ray, cell, ta, tb)) {
            const SplitVoxel v = voxels[voxelIndex(cell[0], cell[1], cell[2])];
            if (v.uniform()) {
                const TfEntry& e = f.tf.lookup(float(v.front));
                put(acc, uniformColour(e, v.plane, dir), e.sigma, tb - ta, float(v.front));
            } else {
                splitVoxel(v, n, cell, ray, dir, ta, tb, acc);
            }
            if (acc.c.a >= f.terminateAlpha) return;
        }
    }

    // A uniform voxel's colour: shaded with the gradient normal the store put in its plane word
    // (store/uniform_normals.h); ambient only where there is none (plane 0), where the voxel is
    // transparent, and for the maximum, which draws no light.
    SVR_HOSTDEV Vec3 uniformColour(const TfEntry& e, std::uint32_t plane, Vec3 dir) const {
        if (plane == 0u || !(e.sigma > 0.f) || f.blend == BlendMode::Maximum)
            return ambientOnly(e, f.lighting);
        return shade(e, lightTermsAlong(decodeUniformDirection(plane) * f.invSpacing, dir, f.lighting,
                                        f.specular));
    }

    // A split voxel's light, worked out when a visible part first needs it: a third of the
    // split voxels a ray meets it crosses only on their clear side (the air beside a surface),
    // and they draw nothing.
    struct PlaneLight {
        Vec3 normal; // along the plane's normal, world units
        bool ready = false;
        LightTerms terms{};
    };

    // `e`'s colour in the plane's light; none where it is clear (nothing is drawn) and for the
    // maximum, which draws no light.
    SVR_HOSTDEV Vec3 lit(const TfEntry& e, Vec3 dir, PlaneLight& light) const {
        if (f.blend != BlendMode::Composite || !(e.sigma > 0.f)) return Vec3{};
        if (!light.ready) {
            light.terms = lightTermsAlong(light.normal, dir, f.lighting, f.specular);
            light.ready = true;
        }
        return shade(e, light.terms);
    }

    // One split voxel over [ta, tb]. The plane { p : dot(nv, p - c) = d } lives in the voxel's
    // own units (side 1, index space of its level), nv pointing from B to F.
    SVR_HOSTDEV void splitVoxel(const SplitVoxel& v, const CutNode& n, const int* cell,
                                const IndexRay& ray, Vec3 dir, float ta, float tb,
                                Accumulator& acc) const {
        const TfEntry& ef = f.tf.lookup(float(v.front));
        const TfEntry& eb = f.tf.lookup(float(v.back));
        const bool band = f.splitEdgeHalf > 0.f && f.blend == BlendMode::Composite;
        // Both sides transparent: nothing to draw, unless the edge band passes a visible value
        // between them (an impulsive transfer function's shell between two clear materials).
        const bool clearSides = !(ef.sigma > 0.f) && !(eb.sigma > 0.f);
        if (clearSides && !(band && f.tf.visibleBetween(float(v.front), float(v.back)))) return;
        // nv along the unit normal; `scale` makes its products the unit normal's, per voxel.
        const Vec3 nv = decodePlaneDirection(v.plane);
        const float offset = decodePlaneOffset(v.plane);
        const float inv = 1.f / n.cellSize, scale = inv / length(nv);
        Vec3 centre = n.gridOrigin +
                      Vec3(float(cell[0]) + 0.5f, float(cell[1]) + 0.5f, float(cell[2]) + 0.5f) *
                          n.cellSize;
        float nd = dot(nv, ray.d) * scale;                       // per mm
        float side0 = dot(nv, ray.at(ta) - centre) * scale - offset; // > 0: on the F side
        PlaneLight light{nv * f.invSpacing};
        const float vf = float(v.front), vb = float(v.back);
        if (fabsf(nd) < 1e-12f) { // parallel to the plane: the side of the segment's middle
            float mid = dot(nv, ray.at(0.5f * (ta + tb)) - centre) * scale - offset;
            // Within the edge band the ray keeps one value of it, its distance from the plane
            // (in this level's voxels; the band's half-width is splitEdgeHalf level-0 voxels).
            const float halfBand = f.splitEdgeHalf * inv;
            if (band && fabsf(mid) < halfBand) {
                const float value = vb + (vf - vb) * (0.5f + 0.5f * mid / halfBand);
                const TfEntry& e = f.tf.lookup(value);
                put(acc, lit(e, dir, light), e.sigma, tb - ta, value);
                return;
            }
            if (mid >= 0.f)
                put(acc, lit(ef, dir, light), ef.sigma, tb - ta, vf);
            else
                put(acc, lit(eb, dir, light), eb.sigma, tb - ta, vb);
            return;
        }
        bool frontFirst = nd <= 0.f;
        float tPlane = ta - side0 / nd;
        const TfEntry& e1 = frontFirst ? ef : eb;
        const TfEntry& e2 = frontFirst ? eb : ef;
        float v1 = frontFirst ? vf : vb, v2 = frontFirst ? vb : vf;
        if (band) {
            // The edge band: [tPlane - h, tPlane + h] along the ray, the value linear from v1 to
            // v2 across it; the part inside this voxel is one segment with the transfer function
            // at its middle value (the average over the values it passes measured the same and
            // cost a fifth of the frame), or, where both sides are transparent, that average:
            // the visible values between them are what there is to see.
            const float h = f.splitEdgeHalf * inv / fabsf(nd);
            const float r0 = maxf(ta, tPlane - h), r1 = minf(tb, tPlane + h);
            if (r1 > r0) {
                const float k = (v2 - v1) / (2.f * h);
                const float wa = v1 + k * (r0 - (tPlane - h)), wb = v1 + k * (r1 - (tPlane - h));
                const TfEntry e = clearSides ? f.tf.average(wa, wb, minf(vf, vb), maxf(vf, vb))
                                             : f.tf.lookup(0.5f * (wa + wb));
                if (r0 > ta) put(acc, lit(e1, dir, light), e1.sigma, r0 - ta, v1);
                put(acc, lit(e, dir, light), e.sigma, r1 - r0, 0.5f * (wa + wb));
                if (tb > r1) put(acc, lit(e2, dir, light), e2.sigma, tb - r1, v2);
                return;
            }
        }
        if (!(tPlane > ta)) {
            put(acc, lit(e2, dir, light), e2.sigma, tb - ta, v2);
        } else if (!(tPlane < tb)) {
            put(acc, lit(e1, dir, light), e1.sigma, tb - ta, v1);
        } else {
            put(acc, lit(e1, dir, light), e1.sigma, tPlane - ta, v1);
            put(acc, lit(e2, dir, light), e2.sigma, tb - tPlane, v2);
        }
    }

    SVR_HOSTDEV float value(const std::uint16_t* voxels, int i, int j, int k) const {
        int l = -f.apron, h = f.brickEdge - 1 + f.apron;
        i = i < l ? l : (i > h ? h : i);
        j = j < l ? l : (j > h ? h : j);
        k = k < l ? l : (k > h ? h : k);
        return float(voxels[voxelIndex(i, j, k)]);
    }

    // The light for the surface an index-space gradient shows; false when it is degenerate.
    SVR_HOSTDEV bool gradientLight(Vec3 g, Vec3 dir, LightTerms& light) const {
        Vec3 w = g * f.invSpacing;
        float l = length(w);
        if (!(l > 1e-6f)) return false;
        light = lightTermsFor(fabsf(dot(w, dir)) / l, f.lighting, f.specular);
        return true;
    }

    SVR_HOSTDEV void nearestSpan(const CutNode& n, const IndexRay& ray, Vec3 dir, float t0,
                                 float t1, Accumulator& acc) const {
        const std::uint16_t* voxels = f.valueBricks[n.slot];
        VoxelDda dda;
        dda.init(ray, n, f.brickEdge, t0, t1);
        int c[3];
        float ta, tb;
        while (dda.next(ray, c, ta, tb)) {
            float v = float(voxels[voxelIndex(c[0], c[1], c[2])]);
            const TfEntry& e = f.tf.lookup(v);
            if (!(e.sigma > 0.f)) continue;
            if (f.blend == BlendMode::Maximum) {
                put(acc, Vec3(), e.sigma, tb - ta, v);
                continue;
            }
            Vec3 g(value(voxels, c[0] + 1, c[1], c[2]) - value(voxels, c[0] - 1, c[1], c[2]),
                   value(voxels, c[0], c[1] + 1, c[2]) - value(voxels, c[0], c[1] - 1, c[2]),
                   value(voxels, c[0], c[1], c[2] + 1) - value(voxels, c[0], c[1], c[2] - 1));
            LightTerms light;
            Vec3 color = gradientLight(g, dir, light) ? shade(e, light) : ambientOnly(e, f.lighting);
            acc.add(color, e.sigma, tb - ta);
            if (acc.c.a >= f.terminateAlpha) return;
        }
    }

    // Samples at steps of linearStep data voxels over the leaf's [t0, t1], each at
    // `sampleOffset` of its step; those whose t lies in [ta, tb).
    SVR_HOSTDEV void linearSpan(const CutNode& n, const IndexRay& ray, Vec3 dir, float t0,
                                float t1, float ta, float tb, float sampleOffset,
                                Accumulator& acc) const {
        const std::uint16_t* voxels = f.valueBricks[n.slot];
        float step = f.linearStep * n.cellSize * f.minSpacing; // in mm
        int count = int(ceilf((t1 - t0) / step));
        if (count < 1) count = 1;
        float dt = (t1 - t0) / float(count);
        float inv = 1.f / n.cellSize;
        int first = ta > t0 ? int(ceilf((ta - t0) / dt - sampleOffset)) : 0;
        int last = tb < t1 ? int(ceilf((tb - t0) / dt - sampleOffset)) : count;
        first = first < 0 ? 0 : first;
        last = last > count ? count : last;
        const int cornerLo = -f.apron, cornerHi = f.brickEdge - 1 + f.apron; // i0 and i0 + 1 in
        const int sy = f.brickEdge + 2 * f.apron, sz = sy * sy;
        for (int s = first; s < last; ++s) {
            float t = t0 + (float(s) + sampleOffset) * dt;
            Vec3 q = (ray.at(t) - n.gridOrigin) * inv - Vec3(0.5f); // voxel centres at integers
            int i0 = floorToInt(q.x), j0 = floorToInt(q.y), k0 = floorToInt(q.z);
            float fx = q.x - float(i0), fy = q.y - float(j0), fz = q.z - float(k0);
            float c000, c100, c010, c110, c001, c101, c011, c111;
            if (i0 >= cornerLo && i0 < cornerHi && j0 >= cornerLo && j0 < cornerHi &&
                k0 >= cornerLo && k0 < cornerHi) { // the whole cell inside the array: no clamps
                const std::uint16_t* p = voxels + voxelIndex(i0, j0, k0);
                c000 = float(p[0]);
                c100 = float(p[1]);
                c010 = float(p[sy]);
                c110 = float(p[sy + 1]);
                c001 = float(p[sz]);
                c101 = float(p[sz + 1]);
                c011 = float(p[sz + sy]);
                c111 = float(p[sz + sy + 1]);
            } else {
                c000 = value(voxels, i0, j0, k0);
                c100 = value(voxels, i0 + 1, j0, k0);
                c010 = value(voxels, i0, j0 + 1, k0);
                c110 = value(voxels, i0 + 1, j0 + 1, k0);
                c001 = value(voxels, i0, j0, k0 + 1);
                c101 = value(voxels, i0 + 1, j0, k0 + 1);
                c011 = value(voxels, i0, j0 + 1, k0 + 1);
                c111 = value(voxels, i0 + 1, j0 + 1, k0 + 1);
            }
            float x00 = c000 + (c100 - c000) * fx, x10 = c010 + (c110 - c010) * fx;
            float x01 = c001 + (c101 - c001) * fx, x11 = c011 + (c111 - c011) * fx;
            float y0 = x00 + (x10 - x00) * fy, y1 = x01 + (x11 - x01) * fy;
            float v = y0 + (y1 - y0) * fz;
            // Gradient of the trilinear cell itself: no extra fetches. Computed here only
            // when pre-integrating; otherwise after the transparent samples are passed over.
            auto gradient = [&]() {
                float dx0 = (c100 - c000) + ((c110 - c010) - (c100 - c000)) * fy;
                float dx1 = (c101 - c001) + ((c111 - c011) - (c101 - c001)) * fy;
                float dy0 = x10 - x00, dy1 = x11 - x01;
                return Vec3(dx0 + (dx1 - dx0) * fz, dy0 + (dy1 - dy0) * fz, y1 - y0);
            };
            TfEntry e = f.tf.lookup(v);
            Vec3 g;
            const bool preintegrate = f.preintegrate && f.blend == BlendMode::Composite;
            if (preintegrate) {
                g = gradient();
                // The values the sample's step passes, linear in t through it (its gradient
                // along the ray), held within the cell's corner values (so that every skip of
                // empty space stays exact, and an edge's slope does not overshoot it); the
                // transfer function averaged over them.
                const float slope = dot(g, ray.d) * inv * 0.5f * dt;
                const float lo = minf(minf(minf(c000, c100), minf(c010, c110)),
                                      minf(minf(c001, c101), minf(c011, c111)));
                const float hi = maxf(maxf(maxf(c000, c100), maxf(c010, c110)),
                                      maxf(maxf(c001, c101), maxf(c011, c111)));
                e = f.tf.average(v - slope, v + slope, lo, hi);
            }
            if (!(e.sigma > 0.f)) continue;
            if (f.blend == BlendMode::Maximum) {
                acc.take(v, e.sigma, dt);
                continue;
            }
            if (!preintegrate) g = gradient();
            LightTerms light;
            Vec3 color = gradientLight(g, dir, light) ? shade(e, light) : ambientOnly(e, f.lighting);
            acc.add(color, e.sigma, dt);
            if (acc.c.a >= f.terminateAlpha) return;
        }
    }
};

} // namespace svr
