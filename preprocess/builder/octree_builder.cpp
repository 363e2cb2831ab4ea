#include "builder/octree_builder.h"

#include <pthread.h>
#include <sys/resource.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <thread>
#include <vector>

#include "builder/downsample.h"
#include "builder/downsample_rows.h"
#include "builder/job_thread.h"
#include "builder/split_fit.h"
#include "core/error.h"
#include "core/progress.h"
#include "core/thread_pool.h"
#include "octree/level_geometry.h"
#include "store/brick_store.h"
#include "store/store_format.h"
#include "volume/volume_stats.h"

namespace svr {

namespace {

// Slices a level retains: a brick row plus the linear apron on both sides, which also covers
// the 6-slice window of the split fit.
int retainedSlices(int brickEdge) { return std::max(brickEdge + 2, kFitWindow) + 1; }

// Brick rows queued for the row writer at most; each holds its slices (a brick row's worth of
// one level) until it is stored.
constexpr std::size_t kPendingRows = 2;

// Slices are written in full right after they are allocated, so their allocator leaves the
// elements default-initialised instead of zero-filling them first (memset was 5 % of a build).
template <typename T>
struct NoFillAllocator : std::allocator<T> {
    template <typename U>
    struct rebind {
        using other = NoFillAllocator<U>;
    };
    NoFillAllocator() = default;
    template <typename U>
    NoFillAllocator(const NoFillAllocator<U>&) noexcept {}
    template <typename U>
    void construct(U* p) noexcept {
        ::new (static_cast<void*>(p)) U;
    }
    template <typename U, typename... Args>
    void construct(U* p, Args&&... args) {
        ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
    }
};

template <typename T>
using Slice = std::vector<T, NoFillAllocator<T>>;
template <typename T>
using SlicePtr = std::shared_ptr<const Slice<T>>;

// What a level retains, by z, for as long as some consumer still needs it.
template <typename Item>
class ZWindow {
public:
    void put(std::int64_t z, std::shared_ptr<const Item> item) { mItems[z] = std::move(item); }
    // z must be within [0, depth) and still retained; callers clamp first.
    const Item& item(std::int64_t z) const { return *mItems.at(z); }
    const std::shared_ptr<const Item>& share(std::int64_t z) const { return mItems.at(z); }
    void dropBelow(std::int64_t z) { mItems.erase(mItems.begin(), mItems.lower_bound(z)); }

private:
    std::map<std::int64_t, std::shared_ptr<const Item>> mItems;
};

template <typename T>
class SliceWindow : public ZWindow<Slice<T>> {
public:
    const T* at(std::int64_t z) const { return this->item(z).data(); }
};

// Seconds since `start`, for BuildTimings.
double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// A sum of seconds that several threads add to.
class SecondsSum {
public:
    void add(double seconds) { mNanos += std::int64_t(seconds * 1e9); }
    double seconds() const { return double(mNanos.load()) * 1e-9; }

private:
    std::atomic<std::int64_t> mNanos{0};
};

std::int64_t clampIndex(std::int64_t v, std::int64_t size) {
    return v < 0 ? 0 : (v >= size ? size - 1 : v);
}

// lo[i] = min(a[i - 1 .. i + 1]), hi[i] = max(b[i - 1 .. i + 1]), clipped to [0, n).
void spread3(const std::uint16_t* a, const std::uint16_t* b, std::int64_t n, std::uint16_t* lo,
             std::uint16_t* hi) {
    if (n == 1) {
        lo[0] = a[0];
        hi[0] = b[0];
        return;
    }
    lo[0] = std::min(a[0], a[1]);
    hi[0] = std::max(b[0], b[1]);
    for (std::int64_t i = 1; i + 1 < n; ++i) {
        lo[i] = std::min({a[i - 1], a[i], a[i + 1]});
        hi[i] = std::max({b[i - 1], b[i], b[i + 1]});
    }
    lo[n - 1] = std::min(a[n - 2], a[n - 1]);
    hi[n - 1] = std::max(b[n - 2], b[n - 1]);
}

// lo = min(lo, a), hi = max(hi, b) element-wise (a loop the compiler vectorises).
void minMaxInto(const std::uint16_t* __restrict a, const std::uint16_t* __restrict b,
                std::int64_t n, std::uint16_t* __restrict lo, std::uint16_t* __restrict hi) {
    for (std::int64_t i = 0; i < n; ++i) {
        lo[i] = std::min(lo[i], a[i]);
        hi[i] = std::max(hi[i], b[i]);
    }
}

// Per-slice min/max of the split-fit window in x and y (indices of the next level), so the
// common case, a window whose values differ by less than the threshold, is decided without
// gathering the 216 voxels.
struct RangeSlice {
    Slice<std::uint16_t> lo, hi; // (W' x H'), W' = ceil(W / 2); written whole by makeRangesOf
};

template <typename Voxel>
std::uint16_t voxelLow(const Voxel& v);
template <typename Voxel>
std::uint16_t voxelHigh(const Voxel& v);
template <>
std::uint16_t voxelLow(const std::uint16_t& v) { return v; }
template <>
std::uint16_t voxelHigh(const std::uint16_t& v) { return v; }
template <>
std::uint16_t voxelLow(const SplitVoxel& v) { return std::min(v.front, v.back); }
template <>
std::uint16_t voxelHigh(const SplitVoxel& v) { return std::max(v.front, v.back); }


// The slices one brick row reads, in z order from its first (apron included; clamped copies
// at the volume's ends), held by the row's job so the pipeline may drop them meanwhile.
struct RowSlices {
    std::vector<SlicePtr<SplitVoxel>> split;
    std::vector<SlicePtr<std::uint16_t>> values;
};

struct LevelStats {
    std::int64_t voxels = 0;
    std::int64_t splitVoxels = 0;
};

class Pipeline {
public:
    Pipeline(const VolumeInfo& info, const LevelGeometry& geometry, const FitParams& fit,
             DatasetWriter& writer, ThreadPool& pool)
        : mInfo(info), mGeometry(geometry), mFit(fit), mWriter(writer), mPool(pool),
          mStages(std::size_t(geometry.levelCount)), mStats(std::size_t(geometry.levelCount)),
          mPipelineThread(std::this_thread::get_id()), mRows(kPendingRows, "svr-rows") {
        for (int level = 0; level < geometry.levelCount; ++level) mStages[std::size_t(level)].level = level;
    }

    // Level-0 slice z (stored values).
    void pushSource(std::int64_t z, SlicePtr<std::uint16_t> values) {
        Stage& s = mStages[0];
        s.values.put(z, values);
        s.ranges.put(z, makeRanges(0, values->data()));
        s.received = z + 1;
        process(0);
    }

    const std::vector<LevelStats>& stats() const { return mStats; }

    // The pipeline's and the row jobs' parts of `t` (the reader's are buildDataset's).
    void timings(BuildTimings& t) const {
        t.childSlices = mChildSlices;
        t.rowsOnPipeline = mRowsOnPipeline.seconds();
        t.rowsOnWriter = mRowsOnWriter.seconds();
        t.stores = mWriter.storeSeconds();
    }

private:
    struct Stage {
        int level = 0;
        SliceWindow<std::uint16_t> values;  // level 0: the data, shared by all three methods
        SliceWindow<SplitVoxel> split;      // levels >= 1
        SliceWindow<std::uint16_t> nearest; // levels >= 1
        SliceWindow<std::uint16_t> linear;  // levels >= 1
        ZWindow<RangeSlice> ranges;         // split-fit window ranges, per slice of this level
        std::int64_t received = 0;          // slices received so far
        std::int64_t nextRow = 0;           // next brick row (z) of Split/Nearest to write
        std::int64_t nextLinearRow = 0;     // linear rows wait one slice longer (apron)
        std::int64_t nextChild = 0;         // next slice of the next level to produce
    };

    std::int64_t dim(int level, int axis) const { return mGeometry.voxels[std::size_t(level)][std::size_t(axis)]; }

    // Called after each slice arrives at `level`: writes finished brick rows, produces the
    // next level's slices whose window is complete, and forgets slices nobody needs.
    void process(int level) {
        Stage& s = mStages[std::size_t(level)];
        const std::int64_t depth = dim(level, 2), edge = mGeometry.brickEdge;
        const std::int64_t last = s.received - 1;
        const std::int64_t rows = mGeometry.bricks[std::size_t(level)][2];
        while (s.nextRow < rows && std::min((s.nextRow + 1) * edge - 1, depth - 1) <= last) {
            writeRow(level, s.nextRow, false);
            ++s.nextRow;
        }
        while (s.nextLinearRow < rows && std::min((s.nextLinearRow + 1) * edge, depth - 1) <= last) {
            writeRow(level, s.nextLinearRow, true);
            ++s.nextLinearRow;
        }
        if (level + 1 < mGeometry.levelCount) {
            while (s.nextChild < dim(level + 1, 2) &&
                   std::min(2 * s.nextChild + 3, depth - 1) <= last) {
                produceChildSlice(level, s.nextChild);
                ++s.nextChild;
            }
        }
        std::int64_t keep = std::min({s.nextRow * edge, s.nextLinearRow * edge - 1, 2 * s.nextChild - 2});
        if (level + 1 >= mGeometry.levelCount) keep = std::min(s.nextRow * edge, s.nextLinearRow * edge - 1);
        keep = std::max<std::int64_t>(0, keep);
        s.values.dropBelow(keep);
        s.split.dropBelow(keep);
        s.nearest.dropBelow(keep);
        s.linear.dropBelow(keep);
        s.ranges.dropBelow(keep);
    }

    // The window of parent x2 covers children 2 x2 - 2 .. 2 x2 + 3 (clamped), which are the
    // child pairs x2 - 1 .. x2 + 1 clipped to the row: a clamped child repeats one already in
    // the window, so it changes neither the minimum nor the maximum. Likewise in y.
    template <typename Voxel>
    std::shared_ptr<RangeSlice> makeRangesOf(int level, const Voxel* slice) {
        const std::int64_t w = dim(level, 0), h = dim(level, 1);
        const std::int64_t w2 = (w + 1) / 2, h2 = (h + 1) / 2;
        auto out = std::make_shared<RangeSlice>();
        out->lo.resize(std::size_t(w2 * h2));
        out->hi.resize(std::size_t(w2 * h2));
        // Every row of these is written below, so they are not zeroed first (that would be the
        // pipeline thread's, serially: 8 MB for a 2048^2 slice).
        Slice<std::uint16_t> rowLo(std::size_t(w2 * h)), rowHi(std::size_t(w2 * h));
        mPool.parallelFor(h, [&](std::int64_t y) {
            const Voxel* row = slice + y * w;
            std::vector<std::uint16_t> pairLo(static_cast<std::size_t>(w2)), pairHi(static_cast<std::size_t>(w2));
            for (std::int64_t p = 0; p < w2; ++p) {
                const Voxel& a = row[2 * p];
                const Voxel& b = row[std::min(2 * p + 1, w - 1)];
                pairLo[std::size_t(p)] = std::min(voxelLow(a), voxelLow(b));
                pairHi[std::size_t(p)] = std::max(voxelHigh(a), voxelHigh(b));
            }
            spread3(pairLo.data(), pairHi.data(), w2, rowLo.data() + y * w2, rowHi.data() + y * w2);
        }, 16);
        mPool.parallelFor(h2, [&](std::int64_t y2) {
            std::uint16_t* lo = out->lo.data() + y2 * w2;
            std::uint16_t* hi = out->hi.data() + y2 * w2;
            std::fill(lo, lo + w2, std::uint16_t(0xffff));
            std::fill(hi, hi + w2, std::uint16_t(0));
            const std::int64_t y0 = std::max<std::int64_t>(0, 2 * y2 - 2), y1 = std::min(h - 1, 2 * y2 + 3);
            for (std::int64_t y = y0; y <= y1; ++y)
                minMaxInto(rowLo.data() + y * w2, rowHi.data() + y * w2, w2, lo, hi);
        }, 8);
        return out;
    }

    std::shared_ptr<const RangeSlice> makeRanges(int level, const std::uint16_t* slice) {
        if (level + 1 >= mGeometry.levelCount) return std::make_shared<RangeSlice>();
        return makeRangesOf(level, slice);
    }
    std::shared_ptr<const RangeSlice> makeRanges(int level, const SplitVoxel* slice) {
        if (level + 1 >= mGeometry.levelCount) return std::make_shared<RangeSlice>();
        return makeRangesOf(level, slice);
    }

    // Slice k of level+1 from level's slices 2k-2 .. 2k+3 (clamped), then what it completes.
    void produceChildSlice(int level, std::int64_t k) {
        const auto start = std::chrono::steady_clock::now();
        makeChildSlice(level, k);
        mChildSlices += secondsSince(start);
        process(level + 1);
    }

    void makeChildSlice(int level, std::int64_t k) {
        Stage& s = mStages[std::size_t(level)];
        const std::int64_t w = dim(level, 0), h = dim(level, 1), d = dim(level, 2);
        const std::int64_t w2 = dim(level + 1, 0), h2 = dim(level + 1, 1);
        auto split = std::make_shared<Slice<SplitVoxel>>(std::size_t(w2 * h2));
        auto nearest = std::make_shared<Slice<std::uint16_t>>(std::size_t(w2 * h2));
        auto linear = std::make_shared<Slice<std::uint16_t>>(std::size_t(w2 * h2));

        const RangeSlice* ranges[kFitWindow];
        for (int dz = 0; dz < kFitWindow; ++dz)
            ranges[dz] = &s.ranges.item(clampIndex(2 * k - 2 + dz, d));

        const bool levelZero = level == 0;
        const std::uint16_t* values[kFitWindow] = {};
        const SplitVoxel* splits[kFitWindow] = {};
        for (int dz = 0; dz < kFitWindow; ++dz) {
            std::int64_t z = clampIndex(2 * k - 2 + dz, d);
            if (levelZero) values[dz] = s.values.at(z);
            else splits[dz] = s.split.at(z);
        }
        const std::uint16_t* nearestIn[2];
        const std::uint16_t* linearIn[2];
        for (int dz = 0; dz < 2; ++dz) {
            std::int64_t z = clampIndex(2 * k + dz, d);
            nearestIn[dz] = levelZero ? s.values.at(z) : s.nearest.at(z);
            linearIn[dz] = levelZero ? s.values.at(z) : s.linear.at(z);
        }

        std::vector<std::vector<std::int32_t>> fitsOfRow(static_cast<std::size_t>(h2)); // x2 of fits
        const bool label = mFit.label;
        const float threshold = mFit.threshold;
        mPool.parallelFor(h2, [&](std::int64_t y2) {
            std::vector<std::int32_t>& rowFits = fitsOfRow[std::size_t(y2)];
            // Baselines of the whole row: the 8 children of each parent.
            ChildRows nearestRows{{}, w}, linearRows{{}, w};
            for (int r = 0; r < 4; ++r) {
                const std::int64_t y = clampIndex(2 * y2 + (r & 1), h);
                nearestRows.rows[r] = nearestIn[r >> 1] + y * w;
                linearRows.rows[r] = linearIn[r >> 1] + y * w;
            }
            std::uint16_t* nearestRow = nearest->data() + y2 * w2;
            std::uint16_t* linearRow = linear->data() + y2 * w2;
            if (label) majorityAndAverageRow(nearestRows, linearRows, nearestRow, linearRow);
            else medianAndAverageRow(nearestRows, linearRows, nearestRow, linearRow);
            // The split-fit window's value range of every parent of the row.
            std::vector<std::uint16_t> rowLo(std::size_t(w2), 0xffff), rowHi(std::size_t(w2), 0);
            for (int dz = 0; dz < kFitWindow; ++dz)
                minMaxInto(ranges[dz]->lo.data() + y2 * w2, ranges[dz]->hi.data() + y2 * w2, w2,
                           rowLo.data(), rowHi.data());

            for (std::int64_t x2 = 0; x2 < w2; ++x2) {
                const std::size_t o = std::size_t(y2 * w2 + x2);
                const std::uint16_t lo = rowLo[std::size_t(x2)], hi = rowHi[std::size_t(x2)];
                const bool flat = label ? lo == hi : float(hi - lo) < threshold;
                if (flat && levelZero) { // level 0: linear's average is the children's mean
                    (*split)[o] = makeUniformVoxel(label ? lo : linearRow[x2]);
                    continue;
                }
                if (flat && label) {
                    (*split)[o] = makeUniformVoxel(lo);
                    continue;
                }
                // Most windows that reach the threshold hold an interface outside the
                // footprint: decided from the 8 children, without gathering the window (a
                // flat window of uniform children, at levels >= 1, is decided here too).
                SplitVoxel children[8];
                for (int c = 0; c < 8; ++c) {
                    std::int64_t x = clampIndex(2 * x2 + (c & 1), w);
                    std::int64_t y = clampIndex(2 * y2 + ((c >> 1) & 1), h);
                    children[c] = levelZero ? makeUniformVoxel(values[2 + (c >> 2)][y * w + x])
                                            : splits[2 + (c >> 2)][y * w + x];
                }
                if (uniformFootprint(children, mFit, (*split)[o])) continue;
                rowFits.push_back(std::int32_t(x2));
            }
        }, 4);

        // The fits, a few per chunk: their cost varies by far more than the rows' above, and a
        // whole row as the last chunk left the other thread waiting.
        std::vector<std::int64_t> fits;
        for (std::int64_t y2 = 0; y2 < h2; ++y2)
            for (std::int32_t x2 : fitsOfRow[std::size_t(y2)]) fits.push_back(y2 * w2 + x2);
        mPool.parallelFor(std::int64_t(fits.size()), [&](std::int64_t i) {
            const std::int64_t o = fits[std::size_t(i)], x2 = o % w2, y2 = o / w2;
            FitWindow window;
            // The window's x run is inside the row except at the borders (then clamped).
            const std::int64_t x0 = 2 * x2 - 2;
            const bool insideX = x0 >= 0 && x0 + kFitWindow <= w;
            for (int dz = 0; dz < kFitWindow; ++dz) {
                for (int dy = 0; dy < kFitWindow; ++dy) {
                    const std::int64_t y = clampIndex(2 * y2 - 2 + dy, h);
                    SplitVoxel* out = window.voxels + (dz * kFitWindow + dy) * kFitWindow;
                    if (insideX && !levelZero) {
                        std::copy(splits[dz] + y * w + x0, splits[dz] + y * w + x0 + kFitWindow, out);
                    } else if (insideX) {
                        const std::uint16_t* row = values[dz] + y * w + x0;
                        for (int dx = 0; dx < kFitWindow; ++dx) out[dx] = makeUniformVoxel(row[dx]);
                    } else {
                        for (int dx = 0; dx < kFitWindow; ++dx) {
                            const std::int64_t x = clampIndex(x0 + dx, w);
                            out[dx] = levelZero ? makeUniformVoxel(values[dz][y * w + x]) : splits[dz][y * w + x];
                        }
                    }
                }
            }
            (*split)[std::size_t(o)] = fitSplitVoxel(window, mFit);
        }, 16);
        std::int64_t splitCount = 0;
        for (std::int64_t o : fits) splitCount += !(*split)[std::size_t(o)].uniform();

        LevelStats& st = mStats[std::size_t(level + 1)];
        st.voxels += w2 * h2;
        st.splitVoxels += splitCount;

        Stage& child = mStages[std::size_t(level + 1)];
        child.split.put(k, split);
        child.nearest.put(k, nearest);
        child.linear.put(k, linear);
        child.ranges.put(k, makeRanges(level + 1, split->data()));
        child.received = k + 1;
    }

    // Writes brick row `bz` of `level`: Split and Nearest (linear=false) or Linear (apron 1).
    // The row is handed to the row writer's thread with the slices it reads, so cutting,
    // compressing and storing it overlaps the fitting of the next slices.
    void writeRow(int level, std::int64_t bz, bool linearRow) {
        Stage& s = mStages[std::size_t(level)];
        // Level 0 is stored once, as Nearest: the store serves Split and Linear level 0 from it.
        std::vector<Method> methods;
        if (linearRow) methods = {Method::Linear};
        else if (level == 0) methods = {Method::Nearest};
        else methods = {Method::Split, Method::Nearest};
        // Linear level 0 has no records, only its nodes (store/linear_apron.h).
        const bool nodesOnly = linearRow && !store::storedLevel(Method::Linear, level);
        const std::int64_t edge = mGeometry.brickEdge, depth = dim(level, 2);
        const std::int64_t apron = linearRow ? 1 : 0;
        RowSlices rows;
        for (std::int64_t z = bz * edge - apron; z < (bz + 1) * edge + apron; ++z) {
            const std::int64_t zc = clampIndex(z, depth);
            for (Method method : methods) {
                if (method == Method::Split) rows.split.push_back(s.split.share(zc));
                else rows.values.push_back(valueWindow(s, level, method).share(zc));
            }
        }
        mRows.post([this, level, bz, methods, nodesOnly, rows = std::move(rows)] {
            const auto start = std::chrono::steady_clock::now();
            const std::int64_t bx = mGeometry.bricks[std::size_t(level)][0];
            const std::int64_t by = mGeometry.bricks[std::size_t(level)][1];
            const std::int64_t perMethod = bx * by, count = perMethod * std::int64_t(methods.size());
            auto keyOf = [&](std::int64_t i) {
                const std::int64_t index = i % perMethod;
                return BrickKey{methods[std::size_t(i / perMethod)], std::uint8_t(level),
                                std::uint32_t(index % bx), std::uint32_t(index / bx), std::uint32_t(bz)};
            };
            // The bricks are cut, encoded and stored on the pool, beside the fit of the next
            // slices, so that one thread's cutting and compressing does not bound the build on
            // many cores; the stores themselves take turns (DatasetWriter).
            mPool.parallelFor(count, [&](std::int64_t i) {
                const BrickKey key = keyOf(i);
                if (nodesOnly) mWriter.putNode(key, linearLevelZeroNode(rows, key));
                else mWriter.putBrick(extractBrick(rows, key));
            }, 1);
            (std::this_thread::get_id() == mPipelineThread ? mRowsOnPipeline : mRowsOnWriter)
                .add(secondsSince(start));
        });
    }

    // The node of linear level-0 brick `key`: the range of its voxels and its one-voxel apron,
    // read from the row's slices (clamped at the volume's border) without copying them.
    NodeInfo linearLevelZeroNode(const RowSlices& rows, const BrickKey& key) const {
        const std::int64_t w = dim(0, 0), h = dim(0, 1), s = mGeometry.brickEdge + 2;
        const std::int64_t x0 = std::int64_t(key.x) * mGeometry.brickEdge - 1;
        const std::int64_t y0 = std::int64_t(key.y) * mGeometry.brickEdge - 1;
        // The run of x inside the volume; the clamped ends repeat its first and last voxel.
        const std::int64_t xa = std::max<std::int64_t>(0, x0), xb = std::min(w, x0 + s);
        std::uint16_t lo = 0xffff, hi = 0;
        for (std::int64_t k = 0; k < s; ++k) {
            const std::uint16_t* plane = rows.values[std::size_t(k)]->data();
            for (std::int64_t j = 0; j < s; ++j) {
                const std::uint16_t* row = plane + clampIndex(y0 + j, h) * w;
                for (std::int64_t x = xa; x < xb; ++x) { // vectorises
                    lo = std::min(lo, row[x]);
                    hi = std::max(hi, row[x]);
                }
            }
        }
        NodeInfo n;
        n.flags = std::uint8_t(NodeInfo::kNodeExists | (lo == hi ? NodeInfo::kNodeUniform : 0));
        n.minValue = lo;
        n.maxValue = hi;
        return n;
    }

    const SliceWindow<std::uint16_t>& valueWindow(const Stage& s, int level, Method method) const {
        return level == 0 ? s.values : (method == Method::Nearest ? s.nearest : s.linear);
    }

    // The brick's voxels, aprons included, copied row by row from the row's slices; voxels
    // past the volume's border repeat the border (clamp). The writer finds uniform bricks and
    // the value range itself.
    Brick extractBrick(const RowSlices& rows, const BrickKey& key) const {
        const int level = key.level;
        const std::int64_t w = dim(level, 0), h = dim(level, 1);
        Brick b;
        b.key = key;
        b.edge = mGeometry.brickEdge;
        b.apron = key.method == Method::Linear ? 1 : 0;
        const std::int64_t stride = b.stride();
        const std::int64_t x0 = std::int64_t(key.x) * b.edge - b.apron;
        const std::int64_t y0 = std::int64_t(key.y) * b.edge - b.apron;
        // The run of x inside the volume, and the clamped voxels on either side of it.
        const std::int64_t inLo = std::max<std::int64_t>(0, -x0);
        const std::int64_t inHi = std::min(stride, w - x0);
        auto copyRows = [&](auto* out, const auto& slices) {
            for (std::int64_t k = 0; k < stride; ++k) {
                const auto* plane = slices[std::size_t(k)]->data();
                for (std::int64_t j = 0; j < stride; ++j, out += stride) {
                    const auto* row = plane + clampIndex(y0 + j, h) * w;
                    for (std::int64_t i = 0; i < inLo; ++i) out[i] = row[0];
                    std::copy(row + x0 + inLo, row + x0 + inHi, out + inLo);
                    for (std::int64_t i = inHi; i < stride; ++i) out[i] = row[w - 1];
                }
            }
        };
        if (key.method == Method::Split) {
            b.split.resize(b.voxelCount());
            copyRows(b.split.data(), rows.split);
        } else {
            b.values.resize(b.voxelCount());
            // Split and Nearest rows hold only Nearest values; a Linear row only Linear values.
            copyRows(b.values.data(), rows.values);
        }
        return b;
    }

public:
    // Waits for every posted brick row to be stored; rethrows the first failure.
    void finish() { mRows.finish(); }

private:
    const VolumeInfo& mInfo;
    const LevelGeometry& mGeometry;
    FitParams mFit;
    DatasetWriter& mWriter;
    ThreadPool& mPool;
    std::vector<Stage> mStages;
    std::vector<LevelStats> mStats;
    const std::thread::id mPipelineThread;
    double mChildSlices = 0.0; // the pipeline thread's only
    SecondsSum mRowsOnPipeline, mRowsOnWriter;
    JobThread mRows; // last: destroyed (joined) first, while the rest is still alive
};

// Adds the values of `v` to `histogram` (`bins` entries; larger values count in the last). With
// 256 bins the counts go to four interleaved tables first: a run of equal values (air, a
// uniform region) then makes four chains of increments instead of one, each waiting on the last.
void countValues(const std::uint16_t* v, std::int64_t n, std::uint64_t* histogram, std::size_t bins) {
    const std::size_t last = bins - 1;
    if (bins != 256) {
        for (std::int64_t i = 0; i < n; ++i) ++histogram[std::min<std::size_t>(v[i], last)];
        return;
    }
    std::uint32_t part[4][256] = {};
    std::int64_t i = 0;
    for (; i + 4 <= n; i += 4) {
        ++part[0][std::min<std::size_t>(v[i], last)];
        ++part[1][std::min<std::size_t>(v[i + 1], last)];
        ++part[2][std::min<std::size_t>(v[i + 2], last)];
        ++part[3][std::min<std::size_t>(v[i + 3], last)];
    }
    for (; i < n; ++i) ++part[0][std::min<std::size_t>(v[i], last)];
    for (std::size_t b = 0; b < 256; ++b)
        histogram[b] += std::uint64_t(part[0][b]) + part[1][b] + part[2][b] + part[3][b];
}

std::uint64_t peakResidentBytes() {
    struct rusage usage {};
    getrusage(RUSAGE_SELF, &usage);
    return std::uint64_t(usage.ru_maxrss) * 1024u;
}


} // namespace

std::uint64_t estimateBuildMemory(const std::array<std::int64_t, 3>& dims, int brickEdge) {
    LevelGeometry g = makeLevelGeometry(dims, brickEdge);
    const std::uint64_t slices = std::uint64_t(retainedSlices(brickEdge));
    std::uint64_t total = 0;
    for (int level = 0; level < g.levelCount; ++level) {
        std::uint64_t area = std::uint64_t(g.voxels[std::size_t(level)][0] * g.voxels[std::size_t(level)][1]);
        // level 0 holds values only; coarser levels hold split + nearest + linear slices.
        std::uint64_t perVoxel = level == 0 ? sizeof(std::uint16_t)
                                            : sizeof(SplitVoxel) + 2 * sizeof(std::uint16_t);
        total += area * slices * perVoxel + area; // + the window ranges (a quarter, lo+hi)
    }
    // Also resident while building: the reader's two slabs of up to 16 slices (one being read,
    // one being pushed), the brick rows the row writer holds (queued and in progress; at most
    // a level-0 row's edge + 2 slices each), the Berkeley DB cache (8 MB), the bricks in flight
    // and the allocator's slack.
    const std::uint64_t sliceBytes = std::uint64_t(dims[0] * dims[1]) * sizeof(std::uint16_t);
    const std::uint64_t slabs = 2 * std::uint64_t(std::min<std::int64_t>(16, std::max<std::int64_t>(1, (64 << 20) / (2 * dims[0] * dims[1])))) * sliceBytes;
    const std::uint64_t rows = (kPendingRows + 1) * std::uint64_t(brickEdge + 2) * sliceBytes;
    return total + total / 4 + slabs + rows + (96ull << 20);
}

float defaultThreshold(const VolumeInfo& info, std::uint32_t minStored, std::uint32_t maxStored) {
    if (info.storedBits == 8) return 10.f;
    return std::max(1.f, 10.f / 255.f * float(maxStored - minStored));
}

BuildReport buildDataset(VolumeSource& source, const std::string& outputDir, const BuildOptions& options) {
    auto start = std::chrono::steady_clock::now();
    VolumeInfo info = source.info();
    if (options.kind) info.kind = *options.kind;
    validate(info, options.sourceName.empty() ? "input" : options.sourceName);
    if (options.brickEdge < 8 || options.brickEdge > 128 || (options.brickEdge & (options.brickEdge - 1)))
        throw Error("--brick must be a power of two from 8 to 128, got " + std::to_string(options.brickEdge));

    BuildReport report;
    report.estimatedMemoryBytes = estimateBuildMemory(info.dims, options.brickEdge);
    if (options.memoryLimitMB > 0 &&
        report.estimatedMemoryBytes > std::uint64_t(options.memoryLimitMB) << 20)
        throw Error("building a " + std::to_string(info.dims[0]) + "x" + std::to_string(info.dims[1]) +
                    "x" + std::to_string(info.dims[2]) + " volume needs about " +
                    std::to_string(report.estimatedMemoryBytes >> 20) + " MB, above --memory-limit " +
                    std::to_string(options.memoryLimitMB) + " (raise it, or use a smaller --brick)");

    const LevelGeometry geometry = makeLevelGeometry(info.dims, options.brickEdge);
    FitParams fit;
    fit.label = info.kind == VolumeKind::Label;
    std::uint32_t preMin = 0, preMax = info.maxStored();
    if (options.threshold) {
        if (!(*options.threshold > 0.f) || !std::isfinite(*options.threshold))
            throw Error("--threshold must be a positive number");
        fit.threshold = *options.threshold;
    } else if (!fit.label && info.storedBits == 16) {
        // The range sets the threshold: from the source when it knows it, else a pass.
        if (auto known = source.storedRange()) {
            preMin = known->lo;
            preMax = known->hi;
        } else {
            VolumeStats pre = computeStats(source, options.showProgress);
            preMin = pre.minStored;
            preMax = pre.maxStored;
        }
        fit.threshold = defaultThreshold(info, preMin, preMax);
    } else {
        fit.threshold = defaultThreshold(info, preMin, preMax);
    }

    ThreadPool pool(options.threads);
    WriterOptions writerOptions;
    writerOptions.verifyThreads = pool.size();
    DatasetWriter writer(outputDir, options.overwrite, writerOptions);
    Pipeline pipeline(info, geometry, fit, writer, pool);

    // Stream the source in slabs; the next slab is read while the current one is processed.
    const std::int64_t sliceVoxels = info.sliceVoxels();
    const std::int64_t slab = std::max<std::int64_t>(1, std::min<std::int64_t>(16, (64 << 20) / (2 * sliceVoxels)));
    const std::uint64_t sourceVoxelBytes = std::uint64_t(info.voxelCount()) * std::uint64_t(bytesPerVoxel(info.sourceType));
    std::vector<std::uint64_t> histogram(info.storedBits == 8 ? 256 : 65536, 0);
    std::unique_ptr<ProgressBar> bar;
    if (options.showProgress) bar = std::make_unique<ProgressBar>("build", sourceVoxelBytes, "MB", 1e6);

    source.rewind();
    // The reader reads a slab straight into its slices and counts the histogram while the
    // pipeline works on the previous slab. One read is in flight at a time, so the histogram
    // is only ever touched by one thread.
    using Slices = std::vector<std::shared_ptr<Slice<std::uint16_t>>>;
    double readerBusy = 0.0, readerWait = 0.0; // one read at a time: never touched at once
    auto readSlab = [&](std::int64_t z0) {
        pthread_setname_np(pthread_self(), "svr-reader");
        const auto readStart = std::chrono::steady_clock::now();
        const std::int64_t count = std::min(slab, info.dims[2] - z0);
        Slices slices(static_cast<std::size_t>(count));
        for (auto& slice : slices) slice = std::make_shared<Slice<std::uint16_t>>(std::size_t(sliceVoxels));
        if (source.slicesAtAnyTime()) { // made, not read: on the pool, beside the fit
            pool.parallelFor(count, [&](std::int64_t i) {
                source.sliceAt(z0 + i, slices[std::size_t(i)]->data());
            }, 1);
        } else {
            for (std::int64_t i = 0; i < count; ++i) source.readSlices(z0 + i, 1, slices[std::size_t(i)]->data());
        }
        for (const auto& slice : slices)
            countValues(slice->data(), sliceVoxels, histogram.data(), histogram.size());
        readerBusy += secondsSince(readStart);
        return slices;
    };
    std::future<Slices> next = std::async(std::launch::async, readSlab, 0);
    for (std::int64_t z0 = 0; z0 < info.dims[2]; z0 += slab) {
        const auto waitStart = std::chrono::steady_clock::now();
        Slices slices = next.get();
        readerWait += secondsSince(waitStart);
        if (z0 + slab < info.dims[2]) next = std::async(std::launch::async, readSlab, z0 + slab);
        const std::int64_t count = std::int64_t(slices.size());
        for (std::int64_t i = 0; i < count; ++i) pipeline.pushSource(z0 + i, std::move(slices[std::size_t(i)]));
        if (bar) bar->add(std::uint64_t(count * sliceVoxels) * std::uint64_t(bytesPerVoxel(info.sourceType)));
    }
    const auto finishStart = std::chrono::steady_clock::now();
    pipeline.finish(); // every brick row stored
    report.timings.finish = secondsSince(finishStart);
    pipeline.timings(report.timings);
    report.timings.readerBusy = readerBusy;
    report.timings.readerWait = readerWait;
    if (bar) bar->finish();

    DatasetMetadata meta;
    meta.volume = info;
    meta.geometry = geometry;
    bool seen = false;
    for (std::size_t v = 0; v < histogram.size(); ++v) {
        if (!histogram[v]) continue;
        if (!seen) meta.minStored = std::uint32_t(v);
        seen = true;
        meta.maxStored = std::uint32_t(v);
    }
    VolumeStats stats;
    stats.histogram = histogram;
    stats.minStored = meta.minStored;
    stats.maxStored = meta.maxStored;
    meta.histogram = binHistogram(stats, 256);
    meta.levels.resize(std::size_t(geometry.levelCount));
    std::int64_t allVoxels = 0, allSplit = 0;
    for (int level = 0; level < geometry.levelCount; ++level) {
        const LevelStats& ls = pipeline.stats()[std::size_t(level)];
        LevelSummary& summary = meta.levels[std::size_t(level)];
        summary.bricks = geometry.brickCount(level);
        summary.splitFraction = ls.voxels ? double(ls.splitVoxels) / double(ls.voxels) : 0.0;
        allVoxels += ls.voxels;
        allSplit += ls.splitVoxels;
    }
    double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    meta.build = {
        {"source", options.sourceName},
        {"threshold", fit.threshold},
        {"brickEdge", options.brickEdge},
        {"threads", pool.size()},
        {"memoryLimitMB", options.memoryLimitMB},
        {"secondsBeforeCommit", seconds},
        {"sourceBytes", sourceVoxelBytes},
    };
    if (options.frame) meta.build["frame"] = *options.frame;
    auto commitStart = std::chrono::steady_clock::now();
    writer.commit(meta);
    report.commitSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - commitStart).count();

    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    report.sourceBytes = sourceVoxelBytes;
    report.databaseBytes = writer.bytesWritten();
    report.directoryBytes = datasetDiskBytes(outputDir);
    report.peakMemoryBytes = peakResidentBytes();
    report.splitPercent = allVoxels ? 100.0 * double(allSplit) / double(allVoxels) : 0.0;
    report.metadata = std::move(meta);
    return report;
}

} // namespace svr
