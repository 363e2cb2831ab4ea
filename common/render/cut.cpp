#include "render/cut.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

namespace svr {

namespace {

class CutBuilder {
public:
    CutBuilder(const BrickProvider& provider, const TransferFunction& tf, const Camera& camera,
               const CutParams& params)
        : mProvider(provider), mGeometry(provider.geometry()), mTf(tf), mCamera(camera),
          mParams(params) {
        const VolumeInfo& v = provider.volume();
        for (int a = 0; a < 3; ++a) mSpacing[a] = float(v.spacing[a]);
        mMaxSpacing = maxComponent(mSpacing);
        mVolume = Box{Vec3(), Vec3(float(v.dims[0]), float(v.dims[1]), float(v.dims[2]))};
        mClip = intersect(mVolume, params.clip);
        mCut.levelHistogram.assign(std::size_t(mGeometry.levelCount), 0);
        makeFrustum();
    }

    Cut run() {
        if (mGeometry.levelCount > 0 && !mClip.empty()) {
            BrickKey root{mParams.method, std::uint8_t(mGeometry.levelCount - 1), 0, 0, 0};
            if (build(root) < 0) mCut.nodes.clear();
        }
        return std::move(mCut);
    }

private:
    Box brickBox(const BrickKey& k) const {
        float side = float(std::int64_t(mGeometry.brickEdge) << k.level);
        Vec3 lo(float(k.x) * side, float(k.y) * side, float(k.z) * side);
        return intersect(Box{lo, lo + Vec3(side)}, mClip);
    }

    // Frustum side planes (and the near plane) as inward normals through a point, world mm.
    void makeFrustum() {
        const Camera& c = mCamera;
        Vec3 f = c.forward;
        mPlanes = 0;
        addPlane(f, c.eye);
        if (c.parallel) {
            Vec3 r = normalize(c.right), u = normalize(c.up);
            addPlane(-r, c.eye + c.right);
            addPlane(r, c.eye - c.right);
            addPlane(-u, c.eye + c.up);
            addPlane(u, c.eye - c.up);
        } else {
            Vec3 corners[4] = {f + c.right + c.up, f - c.right + c.up, f - c.right - c.up,
                               f + c.right - c.up};
            for (int i = 0; i < 4; ++i) {
                Vec3 n = cross(corners[i], corners[(i + 1) % 4]);
                if (dot(n, f) < 0.f) n = -n;
                addPlane(normalize(n), c.eye);
            }
        }
    }
    void addPlane(Vec3 n, Vec3 p) {
        mNormals[mPlanes] = n;
        mOffsets[mPlanes] = dot(n, p);
        ++mPlanes;
    }
    bool outsideFrustum(const Box& indexBox) const {
        Vec3 lo = indexBox.lo * mSpacing, hi = indexBox.hi * mSpacing;
        float slack = 1e-3f * length(hi - lo) + 1e-4f;
        for (int p = 0; p < mPlanes; ++p) {
            Vec3 n = mNormals[p];
            // The box corner farthest along n; outside when even it is behind the plane.
            Vec3 far(n.x >= 0 ? hi.x : lo.x, n.y >= 0 ? hi.y : lo.y, n.z >= 0 ? hi.z : lo.z);
            if (dot(n, far) - mOffsets[p] < -slack) return true;
        }
        return false;
    }

    bool acceptable(const BrickKey& k, const Box& box) const {
        if (k.level == 0) return true;
        Vec3 lo = box.lo * mSpacing, hi = box.hi * mSpacing;
        Vec3 nearest = vmin(vmax(mCamera.eye, lo), hi);
        float voxelMm = float(1 << k.level) * mMaxSpacing;
        return voxelMm * mCamera.pixelsPerMm(length(nearest - mCamera.eye)) <= mParams.tolerance;
    }

    std::int32_t build(const BrickKey& key) {
        NodeInfo info = mProvider.node(key);
        if (!info.exists()) return -1;
        Box box = brickBox(key);
        if (box.empty()) return -1;
        // Nothing visible anywhere below: skip the subtree. (The node's own range is not
        // enough: a thin sheet averaged away at this level still shows at finer ones.)
        if (mParams.skipEmpty && !mTf.anyOpaque(info.subtreeMin, info.subtreeMax)) return -1;
        if (outsideFrustum(box)) return -1;
        const bool leaf = acceptable(key, box);
        // A leaf draws its own data only.
        if (leaf && mParams.skipEmpty && !mTf.anyOpaque(info.minValue, info.maxValue)) return -1;

        std::int32_t index = std::int32_t(mCut.nodes.size());
        CutNode node{};
        node.lo = box.lo;
        node.hi = box.hi;
        for (auto& c : node.child) c = -1;
        node.slot = -1;
        mCut.nodes.push_back(node);

        if (leaf) return makeLeaf(index, key, info) ? index : drop(index);

        bool any = false;
        for (int c = 0; c < 8; ++c) {
            std::int64_t x = 2 * std::int64_t(key.x) + (c & 1);
            std::int64_t y = 2 * std::int64_t(key.y) + ((c >> 1) & 1);
            std::int64_t z = 2 * std::int64_t(key.z) + ((c >> 2) & 1);
            if (!mGeometry.contains(key.level - 1, x, y, z)) continue;
            BrickKey ck{key.method, std::uint8_t(key.level - 1), std::uint32_t(x),
                        std::uint32_t(y), std::uint32_t(z)};
            std::int32_t ci = build(ck);
            mCut.nodes[std::size_t(index)].child[c] = ci;
            any = any || ci >= 0;
        }
        return any ? index : drop(index);
    }

    std::int32_t drop(std::int32_t index) {
        mCut.nodes.resize(std::size_t(index)); // it was the last subtree built
        return -1;
    }

    bool makeLeaf(std::int32_t index, BrickKey key, NodeInfo info) {
        BrickKey data = key;
        bool missing = false;
        while (!info.uniform() && mParams.available && !mParams.available(data)) {
            missing = true;
            if (data.level + 1 >= mGeometry.levelCount) {
                ++mCut.missing;
                return false; // not even the root is there: nothing to draw
            }
            data = BrickKey{data.method, std::uint8_t(data.level + 1), data.x >> 1, data.y >> 1,
                            data.z >> 1};
            info = mProvider.node(data);
        }
        CutNode& n = mCut.nodes[std::size_t(index)];
        n.leaf = 1;
        n.level = data.level;
        n.cellSize = float(1 << data.level);
        float side = float(std::int64_t(mGeometry.brickEdge) << data.level);
        n.gridOrigin = Vec3(float(data.x) * side, float(data.y) * side, float(data.z) * side);
        if (info.uniform()) {
            n.slot = -1;
            n.uniformValue = info.minValue;
            ++mCut.uniformLeaves;
        } else {
            auto found = mSlotOf.find(data.pack());
            if (found == mSlotOf.end()) {
                found = mSlotOf.emplace(data.pack(), std::int32_t(mCut.slots.size())).first;
                mCut.slots.push_back(data);
            }
            n.slot = found->second;
        }
        ++mCut.leaves;
        ++mCut.levelHistogram[data.level];
        if (missing) ++mCut.missing;
        return true;
    }

    const BrickProvider& mProvider;
    const LevelGeometry& mGeometry;
    const TransferFunction& mTf;
    const Camera& mCamera;
    const CutParams& mParams;
    Vec3 mSpacing;
    float mMaxSpacing = 1.f;
    Box mVolume, mClip;
    Vec3 mNormals[5];
    float mOffsets[5] = {};
    int mPlanes = 0;
    std::unordered_map<std::uint64_t, std::int32_t> mSlotOf;
    Cut mCut;
};

} // namespace

ValueRange storedValueRange(const BrickProvider& provider, Method method) {
    const LevelGeometry& g = provider.geometry();
    ValueRange r;
    r.lo = 65535;
    if (g.levelCount == 0) return ValueRange{};
    for (std::int64_t z = 0; z < g.bricks[0][2]; ++z)
        for (std::int64_t y = 0; y < g.bricks[0][1]; ++y)
            for (std::int64_t x = 0; x < g.bricks[0][0]; ++x) {
                NodeInfo n = provider.node(BrickKey{method, 0, std::uint32_t(x), std::uint32_t(y),
                                                    std::uint32_t(z)});
                if (!n.exists()) continue;
                r.lo = std::min(r.lo, n.minValue);
                r.hi = std::max(r.hi, n.maxValue);
                r.any = true;
            }
    return r.any ? r : ValueRange{};
}

Cut buildCut(const BrickProvider& provider, const TransferFunction& tf, const Camera& camera,
             const CutParams& params) {
    return CutBuilder(provider, tf, camera, params).run();
}

} // namespace svr
