// A BrickProvider wrapper whose node ranges cover the node's whole subtree, so the cut's
// empty-space skipping (which drops a subtree on its root's range) cannot lose features that
// only finer levels hold (docs/EVALUATION.md, "Known problems"). svr-bench renders through it
// unless told --store-ranges; the proper fix belongs in the cut or the builder.
// Uniform nodes keep their value as the minimum (the cut draws a uniform leaf with it), so only
// their maximum widens.
#pragma once

#include <memory>
#include <unordered_map>

#include "octree/brick_provider.h"

namespace svr::eval {

class SubtreeRangeProvider : public BrickProvider {
public:
    explicit SubtreeRangeProvider(std::shared_ptr<BrickProvider> base);

    const VolumeInfo& volume() const override { return mBase->volume(); }
    const LevelGeometry& geometry() const override { return mBase->geometry(); }
    NodeInfo node(const BrickKey& key) const override;
    BrickPtr brick(const BrickKey& key) override { return mBase->brick(key); }

private:
    struct Range {
        std::uint16_t lo, hi;
    };
    Range subtree(const BrickKey& key);

    std::shared_ptr<BrickProvider> mBase;
    std::unordered_map<std::uint64_t, Range> mRanges;
};

} // namespace svr::eval
