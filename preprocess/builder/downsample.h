// The baseline pyramids of SPEC §4: a voxel of level L+1 from its 8 children of level L.
// nearest: the median of the 8 (a value that is present) for scalars, the majority for labels;
// linear: the average of the 8, rounded.
#pragma once

#include <algorithm>
#include <cstdint>

namespace svr {

inline std::uint16_t medianOf8(const std::uint16_t* children) {
    std::uint16_t v[8];
    std::copy(children, children + 8, v);
    std::nth_element(v, v + 3, v + 8); // lower median: always one of the children's values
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
