// A damaged brick in the middle of a dataset: the store's reads of it fail (a real Berkeley DB
// store, its read hook failing that one record as a damaged page does). Interactive frames keep
// coming with its ancestor drawn and the brick counted; a final render says what is missing
// instead of throwing; and the brick is not read again every frame.
#include <atomic>
#include <stdexcept>

#include "engine_test_util.h"
#include "render/cut.h"

namespace svr::test {
namespace {

// The finest non-uniform split brick that the default view's cut draws.
BrickKey victimOf(BrickStore& store, const View& view) {
    const ValueRange range = cachedStoredRange(store, view.method);
    TransferFunction tf(view.transferFunction, store.volume(), range.lo, range.hi);
    CutParams params;
    params.method = view.method;
    params.tolerance = view.tolerance;
    params.clip = Box{Vec3(-kInfinity), Vec3(kInfinity)};
    Cut cut = buildCut(store, tf, Camera::make(view.camera, view.width, view.height), params);
    if (cut.slots.empty()) throw std::runtime_error("the view draws no brick");
    BrickKey best = cut.slots[0];
    for (const BrickKey& k : cut.slots)
        if (k.level < best.level) best = k;
    return best;
}

TEST(BrokenBrick, FramesDrawItsAncestorCountItAndSayWhatIsMissing) {
    std::atomic<std::uint64_t> victim{~0ull};
    std::atomic<int> victimReads{0};
    StoreOptions so;
    so.cacheBytes = 0; // every frame would read it again if nothing remembered it
    so.beforeRead = [&](std::uint64_t packed) {
        if (packed != victim) return;
        ++victimReads;
        throw std::runtime_error("injected read error (a damaged page)");
    };
    PhantomDataset d{"phantom:ct:80x72x60", 16, so};
    BrickStore& store = d.store();
    View view = engineView(store.volume(), 0, 160, 120);
    view.method = Method::Split;
    view.tolerance = 0.5f;
    auto renderer = makeEngineRenderer();
    const RenderResult healthy = renderer->render(store, view);
    ASSERT_TRUE(healthy.stats.final);
    const BrickKey bad = victimOf(store, view);
    ASSERT_EQ(bad.level, 0);

    // A fresh renderer and store: the first frame meets the damage.
    d.reopen(so);
    BrickStore& damaged = d.store();
    victim = BrickKey{Method::Nearest, 0, bad.x, bad.y, bad.z}.pack(); // split level 0 is read as nearest
    auto fresh = makeEngineRenderer();
    auto context = fresh->makeContext();
    RenderOptions interactive;
    interactive.waitForBricks = false;
    int readsAfterFirst = -1;
    bool drewSomething = false;
    for (int frame = 0; frame < 6; ++frame) {
        RenderResult r = renderOn(*fresh, *context, damaged, view, frame < 3 ? interactive : RenderOptions{});
        EXPECT_FALSE(r.stats.cancelled);
        if (frame >= 3) { // waiting renders: every load has been tried
            EXPECT_FALSE(r.stats.final) << "frame " << frame;
            EXPECT_GE(r.stats.bricksBroken, 1) << "frame " << frame;
            EXPECT_GE(r.stats.bricksMissing, 1) << "frame " << frame;
            EXPECT_NE(r.stats.problem.find("injected read error"), std::string::npos) << r.stats.problem;
            if (readsAfterFirst < 0) readsAfterFirst = victimReads;
        }
        // The ancestor stands in: pixels are drawn where the healthy frame has them.
        std::size_t opaque = 0;
        for (std::size_t i = 3; i < r.image.rgba.size(); i += 4) opaque += r.image.rgba[i] > 0 && healthy.image.rgba[i] > 0;
        drewSomething = drewSomething || opaque > 0;
    }
    EXPECT_TRUE(drewSomething);
    EXPECT_GE(victimReads.load(), 1);
    EXPECT_EQ(victimReads.load(), readsAfterFirst) << "the broken brick was read again";
}

} // namespace
} // namespace svr::test
