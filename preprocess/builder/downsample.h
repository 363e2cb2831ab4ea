// The baseline pyramids of SPEC §4: a voxel of level L+1 from its 8 children of level L.
// nearest: the median of the 8 (a value that is present) for scalars, the majority for labels;
// linear: the average of the 8, rounded.
#pragma once

#include <algorithm>
#include <cstdint>

namespace svr {

// A sorting network: 19 compare-exchanges sort all 8 in place (branch-free, so a loop of these
// over a row vectorises: downsample_rows.cpp).
inline void sortEight(std::uint16_t v[8]) {
    auto cx = [v](int a, int b) {
        const std::uint16_t lo = std::min(v[a], v[b]), hi = std::max(v[a], v[b]);
        v[a] = lo;
        v[b] = hi;
    };
    cx(0, 2); cx(1, 3); cx(4, 6); cx(5, 7);
    cx(0, 4); cx(1, 5); cx(2, 6); cx(3, 7);
    cx(0, 1); cx(2, 3); cx(4, 5); cx(6, 7);
    cx(2, 4); cx(3, 5);
    cx(1, 4); cx(3, 6);
    cx(1, 2); cx(3, 4); cx(5, 6);
}

// The lower median of the 8 children, v[3] once sorted. (nth_element costs several times more,
// and the builder calls this for every coarse voxel.)
inline std::uint16_t medianOf8(const std::uint16_t* children) {
    std::uint16_t v[8];
    std::copy(children, children + 8, v);
    sortEight(v);
    return v[3];
}

// The most frequent of the 8; ties go to the smallest label, so the result is deterministic.
inline std::uint16_t majorityOf8(const std::uint16_t* children) {
    std::uint16_t best = children[0];
    int bestCount = 0;
    for (int i = 0; i < 8; ++i) {
        int count = 0;
        for (int j = 0; j < 8; ++j) count += children[j] == children[i];
        if (count > bestCount || (count == bestCount && children[i] < best)) {
            best = children[i];
            bestCount = count;
        }
    }
    return best;
}

inline std::uint16_t averageOf8(const std::uint16_t* children) {
    std::uint32_t sum = 4;
    for (int i = 0; i < 8; ++i) sum += children[i];
    return std::uint16_t(sum / 8);
}

} // namespace svr
