#include "render/specular_table.h"

#include <algorithm>
#include <cmath>

namespace svr {

void fillSpecularTable(const Lighting& l, std::vector<float>& table) {
    table.clear();
    const double s = l.shininess, specular = std::fabs(double(l.specular));
    if (!(s >= 2.0) || !(s <= 4096.0) || !std::isfinite(specular)) return;
    // Linear interpolation errs by at most h^2 / 8 max|f''|, f'' = specular s (s - 1) x^(s - 2).
    const double worst = specular * s * (s - 1.0) / 8.0;
    const double size = std::ceil(std::sqrt(worst / 2e-5)) + 2.0;
    if (size > 65536.0) return;
    table.resize(std::size_t(std::max(size, 2.0)));
    for (std::size_t i = 0; i < table.size(); ++i)
        table[i] = float(double(l.specular) * std::pow(double(i) / double(table.size() - 1), s));
}

} // namespace svr
