// The specular term of the lighting as a table (shading.h, SpecularTable), for a host that
// interpolates it instead of raising to the power per shaded sample.
#pragma once

#include <vector>

#include "render/shading.h"

namespace svr {

// Fills `table` with l.specular * x^shininess at x = i / (size - 1), sized so that linear
// interpolation stays within 2e-5 of the power; leaves it empty (use the power) where the power
// is not smooth enough to interpolate (shininess below 2) or would need over 65536 entries.
void fillSpecularTable(const Lighting& l, std::vector<float>& table);

} // namespace svr
