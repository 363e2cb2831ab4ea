// The baseline pyramids (downsample.h) a whole row of parents at a time, for the builder: the
// children of parent x2 are x = 2 x2 and 2 x2 + 1 of four child rows (y, y + 1) x (z, z + 1),
// the last x clamped when the child row is odd. Results are those of medianOf8, majorityOf8
// and averageOf8 bit for bit; the scalar rows run vectorised (AVX2 where the CPU has it).
#pragma once

#include <cstdint>

namespace svr {

struct ChildRows {
    const std::uint16_t* rows[4]; // (y, z), (y + 1, z), (y, z + 1), (y + 1, z + 1), clamped
    std::int64_t width;           // children per row; parents = (width + 1) / 2
};

// Nearest (median) and linear (average) of every parent of a scalar row.
void medianAndAverageRow(const ChildRows& nearestIn, const ChildRows& linearIn,
                         std::uint16_t* nearest, std::uint16_t* linear);

// Nearest (majority) and linear (average) of every parent of a label row.
void majorityAndAverageRow(const ChildRows& nearestIn, const ChildRows& linearIn,
                           std::uint16_t* nearest, std::uint16_t* linear);

} // namespace svr
