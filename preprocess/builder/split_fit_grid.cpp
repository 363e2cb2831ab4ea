// The split fit's window tables (split_fit_grid.h), built once at start-up in baseline code.
#include "builder/split_fit_grid.h"

#include <limits>

namespace svr {
namespace fitgrid {

FitGrid::FitGrid() {
    const float axisWeight[kFitWindow] = {0.25f, 0.5f, 1.f, 1.f, 0.5f, 0.25f};
    float laneTotal[kFitBlockLanes] = {};
    // NaN: no normal can bring a padding block near the plane (a far finite centre can cancel,
    // e.g. 1e6 (1, 1, 1) against n = (1, -1, 0) / sqrt 2).
    const float never = std::numeric_limits<float>::quiet_NaN();
    for (int b = kBlocks; b < kBlockSlots; ++b)
        blockX[b] = blockY[b] = blockZ[b] = never;
    for (int b = 0; b < kBlocks; ++b) {
        const int bi = b % 3, bj = (b / 3) % 3, bk = b / 9;
        blockX[b] = float(bi - 1);
        blockY[b] = float(bj - 1);
        blockZ[b] = float(bk - 1);
        for (int lane = 0; lane < kFitBlockLanes; ++lane) {
            const int i = 2 * bi + (lane & 1), j = 2 * bj + ((lane >> 1) & 1),
                      k = 2 * bk + (lane >> 2);
            const int s = b * kFitBlockLanes + lane;
            voxel[s] = short((k * kFitWindow + j) * kFitWindow + i);
            x[s] = (float(i) - 2.5f) * kChildSide;
            y[s] = (float(j) - 2.5f) * kChildSide;
            z[s] = (float(k) - 2.5f) * kChildSide;
            w[s] = axisWeight[i] * axisWeight[j] * axisWeight[k];
            cell[s] = 1.f;
            foot[s] = b == kFootBlock ? 1.f : 0.f;
            secondMoment += w[s] * x[s] * x[s];
            laneTotal[lane] += w[s];
        }
    }
    // As the vector passes reduce their lanes (split_fit_lanes.h sum8).
    totalWeight = ((laneTotal[0] + laneTotal[1]) + (laneTotal[2] + laneTotal[3])) +
                  ((laneTotal[4] + laneTotal[5]) + (laneTotal[6] + laneTotal[7]));
}

const FitGrid kFitGrid;

} // namespace fitgrid
} // namespace svr
