#include "eval/ray_census.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>

#include "core/error.h"
#include "core/thread_pool.h"
#include "render/cut.h"
#include "render/frame_plan.h"
#include "render/ray_caster.h"

namespace svr::eval {

namespace {

struct Walker {
    const CutNode* nodes;
    int nodeCount;
    const std::vector<const Brick*>* bricks;
    TransferFunctionView tf;
    Camera camera;
    Vec3 invSpacing;
    int edge;
    bool allValues; // visit transparent entries too (scalars: the span between values matters)

    // Calls visit(entry) for every TF entry with sigma > 0 the pixel's ray meets.
    template <class Visit>
    void walk(int pixel, Visit&& visit) const {
        if (nodeCount <= 0) return;
        Vec3 o, d;
        camera.ray(pixel % camera.width, pixel / camera.width, o, d);
        IndexRay ray = IndexRay::make(o, d, invSpacing);
        int stack[kTraversalStack];
        int sp = 0;
        stack[sp++] = 0;
        while (sp > 0) {
            const CutNode& n = nodes[stack[--sp]];
            float t0 = 0.f, t1 = kInfinity;
            if (!clipToBox(ray, Box{n.lo, n.hi}, t0, t1)) continue;
            if (n.leaf) {
                leaf(n, ray, t0, t1, visit);
                continue;
            }
            for (int order = 7; order >= 0; --order) {
                int c = n.child[order ^ ray.signMask];
                if (c >= 0 && sp < kTraversalStack) stack[sp++] = c;
            }
        }
    }

    template <class Visit>
    void leaf(const CutNode& n, const IndexRay& ray, float t0, float t1, Visit& visit) const {
        auto entry = [&](std::uint16_t value) {
            int e = tf.index(float(value));
            if (allValues || tf.entries[e].sigma > 0.f) visit(e);
        };
        if (n.slot < 0) {
            entry(n.uniformValue);
            return;
        }
        const Brick& b = *(*bricks)[std::size_t(n.slot)];
        if (b.uniform) {
            entry(b.uniformValue);
            return;
        }
        VoxelDda dda;
        dda.init(ray, n, edge, t0, t1);
        int c[3];
        float ta, tb;
        const int s = b.stride();
        while (dda.next(ray, c, ta, tb)) {
            std::size_t i = (std::size_t(c[2] + b.apron) * s + std::size_t(c[1] + b.apron)) * s +
                            std::size_t(c[0] + b.apron);
            entry(b.values[i]);
        }
    }
};

template <class T, class Combine>
void separableFilter(std::vector<T>& data, int width, int height, int radius, T empty,
                     Combine combine) {
    if (radius <= 0) return;
    std::vector<T> tmp(data.size(), empty);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            T acc = empty;
            for (int dx = std::max(0, x - radius); dx <= std::min(width - 1, x + radius); ++dx)
                combine(acc, data[std::size_t(y) * width + dx]);
            tmp[std::size_t(y) * width + x] = acc;
        }
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            T acc = empty;
            for (int dy = std::max(0, y - radius); dy <= std::min(height - 1, y + radius); ++dy)
                combine(acc, tmp[std::size_t(dy) * width + x]);
            data[std::size_t(y) * width + x] = acc;
        }
}

Rgb colourOf(const TfEntry& e) { return Rgb{e.r, e.g, e.b}; }

} // namespace

RayCensus RayCensus::take(BrickProvider& provider, const View& viewIn, unsigned threads) {
    View view = viewIn;
    view.method = Method::Nearest;
    view.tolerance = 0.f;
    ValueRange range = storedValueRange(provider, Method::Nearest);
    // No empty-space skipping: the transparent values next to a surface bound the span of
    // values the trilinear field passes through, and node ranges must not decide the census.
    RenderOptions options;
    options.skipEmpty = false;
    FramePlan plan = planFrame(provider, view, options, range);
    Cut cut = plan.hasData ? buildCut(provider, plan.tf, plan.camera, plan.cutParams) : Cut{};
    std::vector<BrickPtr> held;
    std::vector<const Brick*> bricks;
    for (const BrickKey& k : cut.slots) {
        held.push_back(provider.brick(k));
        if (!held.back()) throw Error("ray census: the provider returned no brick");
        bricks.push_back(held.back().get());
    }
    RayCensus census;
    census.mLabels = provider.volume().kind == VolumeKind::Label &&
                     int(plan.tf.entries().size()) <= kMaxCensusLabels;
    Walker w{cut.nodes.data(), int(cut.nodes.size()), &bricks, plan.tf.view(), plan.camera,
             plan.invSpacing, provider.geometry().brickEdge, !census.mLabels};

    census.mWidth = view.width;
    census.mHeight = view.height;
    census.mEntries = plan.tf.entries();
    const std::int64_t pixels = std::int64_t(view.width) * view.height;
    ThreadPool pool(threads);
    if (census.mLabels) {
        const std::size_t words = (census.mEntries.size() + 63) / 64;
        census.mWords = words;
        census.mSets.assign(std::size_t(pixels) * words, 0);
        pool.parallelFor(pixels, [&](std::int64_t p) {
            std::uint64_t* set = &census.mSets[std::size_t(p) * words];
            w.walk(int(p), [set](int e) { set[e >> 6] |= std::uint64_t(1) << (e & 63); });
        }, 256);
    } else {
        const Span none{std::int32_t(census.mEntries.size()), -1};
        census.mSpans.assign(std::size_t(pixels), none);
        pool.parallelFor(pixels, [&](std::int64_t p) {
            Span& s = census.mSpans[std::size_t(p)];
            w.walk(int(p), [&s](int e) {
                s.lo = std::min(s.lo, e);
                s.hi = std::max(s.hi, e);
            });
        }, 256);
    }
    return census;
}

CensusCones RayCensus::cones(int radius) const {
    const std::int64_t pixels = std::int64_t(mWidth) * mHeight;
    const std::vector<TfEntry>& entries = mEntries;
    CensusCones out;
    out.coneOfPixel.assign(std::size_t(pixels), -1);
    if (mLabels) {
        const std::size_t words = mWords;
        std::vector<std::uint64_t> sets = mSets;
        // OR over the window, one word plane at a time (OR is separable).
        if (radius > 0) {
            std::vector<std::uint64_t> plane(static_cast<std::size_t>(pixels));
            for (std::size_t k = 0; k < words; ++k) {
                for (std::int64_t p = 0; p < pixels; ++p) plane[std::size_t(p)] = sets[std::size_t(p) * words + k];
                separableFilter<std::uint64_t>(plane, mWidth, mHeight, radius, 0,
                                               [](std::uint64_t& a, std::uint64_t b) { a |= b; });
                for (std::int64_t p = 0; p < pixels; ++p) sets[std::size_t(p) * words + k] = plane[std::size_t(p)];
            }
        }
        std::unordered_map<std::string, std::int32_t> ids;
        for (std::int64_t p = 0; p < pixels; ++p) {
            const std::uint64_t* set = &sets[std::size_t(p) * words];
            bool any = false;
            for (std::size_t k = 0; k < words; ++k) any = any || set[k] != 0;
            if (!any) continue;
            std::string key(reinterpret_cast<const char*>(set), words * sizeof(std::uint64_t));
            auto found = ids.find(key);
            if (found == ids.end()) {
                std::vector<Rgb> colours;
                for (std::size_t e = 0; e < entries.size(); ++e)
                    if ((set[e >> 6] >> (e & 63)) & 1) colours.push_back(colourOf(entries[e]));
                found = ids.emplace(key, std::int32_t(out.cones.size())).first;
                out.cones.emplace_back(colours);
            }
            out.coneOfPixel[std::size_t(p)] = found->second;
        }
        return out;
    }

    // Scalars: along a piecewise-linear colour curve the entries strictly inside a straight run
    // are mixes of its ends, so only run ends (where the second difference is not zero, or the
    // opacity switches on or off) and the span's own ends can be extreme rays of the cone.
    const Span none{std::int32_t(entries.size()), -1};
    std::vector<Span> spans = mSpans;
    separableFilter<Span>(spans, mWidth, mHeight, radius, none, [](Span& a, Span b) {
        a.lo = std::min(a.lo, b.lo);
        a.hi = std::max(a.hi, b.hi);
    });
    const std::size_t n = entries.size();
    std::vector<int> corners;
    for (std::size_t i = 0; i < n; ++i) {
        if (!(entries[i].sigma > 0.f)) continue;
        bool end = i == 0 || i + 1 == n || !(entries[i - 1].sigma > 0.f) || !(entries[i + 1].sigma > 0.f);
        if (!end) {
            const TfEntry &a = entries[i - 1], &b = entries[i], &c = entries[i + 1];
            float d = std::fabs(a.r - 2.f * b.r + c.r) + std::fabs(a.g - 2.f * b.g + c.g) +
                      std::fabs(a.b - 2.f * b.b + c.b);
            end = d > 1e-5f;
        }
        if (end) corners.push_back(int(i));
    }
    std::map<std::pair<std::int32_t, std::int32_t>, std::int32_t> ids;
    for (std::int64_t p = 0; p < pixels; ++p) {
        Span s = spans[std::size_t(p)];
        if (s.hi < s.lo) continue;
        auto key = std::make_pair(s.lo, s.hi);
        auto found = ids.find(key);
        if (found == ids.end()) {
            std::vector<Rgb> colours;
            for (std::int32_t e : {s.lo, s.hi})
                if (entries[std::size_t(e)].sigma > 0.f) colours.push_back(colourOf(entries[std::size_t(e)]));
            auto first = std::lower_bound(corners.begin(), corners.end(), s.lo);
            for (auto it = first; it != corners.end() && *it <= s.hi; ++it)
                colours.push_back(colourOf(entries[std::size_t(*it)]));
            found = ids.emplace(key, std::int32_t(out.cones.size())).first;
            out.cones.emplace_back(colours);
        }
        out.coneOfPixel[std::size_t(p)] = found->second;
    }
    return out;
}

} // namespace svr::eval
