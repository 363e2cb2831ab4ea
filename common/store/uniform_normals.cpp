#include "store/uniform_normals.h"

#include "core/error.h"

namespace svr::store {

void addUniformNormals(Brick& split, const Brick& values) {
    if (split.uniform || split.split.empty()) return;
    const int edge = split.edge;
    if (values.edge != edge || values.apron != 1)
        throw Error("uniform normals need the same brick's values with a one-voxel apron");
    if (values.uniform) return; // one value over the apron too: every gradient is 0
    const int s = values.stride();
    const std::uint16_t* v = values.values.data();
    const int sy = s, sz = s * s;
    for (int k = 0; k < edge; ++k)
        for (int j = 0; j < edge; ++j) {
            SplitVoxel* row = split.split.data() + (std::size_t(k) * edge + j) * edge;
            const std::uint16_t* c = v + (std::size_t(k + 1) * s + (j + 1)) * s + 1;
            for (int i = 0; i < edge; ++i) {
                SplitVoxel& voxel = row[i];
                if (!voxel.uniform()) continue;
                const std::uint16_t* p = c + i;
                Vec3 g(float(p[1]) - float(p[-1]), float(p[sy]) - float(p[-sy]),
                       float(p[sz]) - float(p[-sz]));
                voxel.plane = encodeUniformNormal(g); // octahedral: no normalising first
            }
        }
}

} // namespace svr::store
