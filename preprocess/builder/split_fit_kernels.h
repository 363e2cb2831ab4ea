// The split fit's two builds (private to the builder and its tests): the same code compiled
// for baseline x86-64 and for AVX2. fitSplitVoxel picks the AVX2 one where the CPU has it;
// both return the same bits (split_fit_lanes.h), which split_fit_test.cpp checks.
#pragma once

#include "builder/split_fit.h"

namespace svr {

SplitVoxel fitSplitVoxelBaseline(const FitWindow& window, const FitParams& params);
SplitVoxel fitSplitVoxelAvx2(const FitWindow& window, const FitParams& params);
// True when fitSplitVoxelAvx2 was compiled for AVX2 and this CPU runs it (else it must not be
// called: it may be the baseline code again on a compiler without -mavx2, or fault).
bool fitAvx2Available();

} // namespace svr
