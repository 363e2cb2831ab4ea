#include "builder/downsample_rows.h"

#include <algorithm>

#include "builder/downsample.h"
#include "core/target_clones.h"

namespace svr {

namespace {

// The 8 children of parent x2 with the last x clamped (the border parent of an odd row).
void childrenOf(const ChildRows& in, std::int64_t x2, std::uint16_t out[8]) {
    const std::int64_t x0 = std::min(2 * x2, in.width - 1), x1 = std::min(2 * x2 + 1, in.width - 1);
    for (int r = 0; r < 4; ++r) {
        out[2 * r] = in.rows[r][x0];
        out[2 * r + 1] = in.rows[r][x1];
    }
}

// Parents whose two children in x both lie inside the row: [0, width / 2).
std::int64_t innerParents(const ChildRows& in) { return in.width / 2; }

// One loop over the inner parents without branches, so the compiler vectorises it (the
// sorting network is medianOf8's).
SVR_AVX2_CLONES
void medianInner(const std::uint16_t* __restrict r0, const std::uint16_t* __restrict r1,
                 const std::uint16_t* __restrict r2, const std::uint16_t* __restrict r3,
                 std::int64_t n, std::uint16_t* __restrict out) {
    for (std::int64_t i = 0; i < n; ++i) {
        std::uint16_t v[8] = {r0[2 * i], r0[2 * i + 1], r1[2 * i], r1[2 * i + 1],
                              r2[2 * i], r2[2 * i + 1], r3[2 * i], r3[2 * i + 1]};
        sortEight(v);
        out[i] = v[3];
    }
}

SVR_AVX2_CLONES
void averageInner(const std::uint16_t* __restrict r0, const std::uint16_t* __restrict r1,
                  const std::uint16_t* __restrict r2, const std::uint16_t* __restrict r3,
                  std::int64_t n, std::uint16_t* __restrict out) {
    for (std::int64_t i = 0; i < n; ++i) {
        const std::uint32_t sum = 4u + r0[2 * i] + r0[2 * i + 1] + r1[2 * i] + r1[2 * i + 1] +
                                  r2[2 * i] + r2[2 * i + 1] + r3[2 * i] + r3[2 * i + 1];
        out[i] = std::uint16_t(sum / 8);
    }
}

void averageRow(const ChildRows& in, std::uint16_t* out) {
    const std::int64_t inner = innerParents(in), parents = (in.width + 1) / 2;
    averageInner(in.rows[0], in.rows[1], in.rows[2], in.rows[3], inner, out);
    for (std::int64_t x2 = inner; x2 < parents; ++x2) {
        std::uint16_t c[8];
        childrenOf(in, x2, c);
        out[x2] = averageOf8(c);
    }
}

} // namespace

void medianAndAverageRow(const ChildRows& nearestIn, const ChildRows& linearIn,
                         std::uint16_t* nearest, std::uint16_t* linear) {
    const std::int64_t inner = innerParents(nearestIn), parents = (nearestIn.width + 1) / 2;
    medianInner(nearestIn.rows[0], nearestIn.rows[1], nearestIn.rows[2], nearestIn.rows[3], inner,
                nearest);
    for (std::int64_t x2 = inner; x2 < parents; ++x2) {
        std::uint16_t c[8];
        childrenOf(nearestIn, x2, c);
        nearest[x2] = medianOf8(c);
    }
    averageRow(linearIn, linear);
}

void majorityAndAverageRow(const ChildRows& nearestIn, const ChildRows& linearIn,
                           std::uint16_t* nearest, std::uint16_t* linear) {
    const std::int64_t parents = (nearestIn.width + 1) / 2;
    for (std::int64_t x2 = 0; x2 < parents; ++x2) {
        std::uint16_t c[8];
        childrenOf(nearestIn, x2, c);
        // Most label windows are one label: skip the counting.
        bool same = true;
        for (int i = 1; i < 8; ++i) same = same && c[i] == c[0];
        nearest[x2] = same ? c[0] : majorityOf8(c);
    }
    averageRow(linearIn, linear);
}

} // namespace svr
