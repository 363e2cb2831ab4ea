// Cancellation: a cancelled frame comes back promptly, says so, and leaves nothing behind (the
// next frame on the same context is the frame it would have been).
#include <atomic>
#include <thread>

#include "engine_test_util.h"

namespace svr::test {
namespace {

PhantomDataset& dataset() {
    static PhantomDataset d{"phantom:ct:80x72x60"};
    return d;
}

TEST(Cancel, ACancelledTokenGivesACancelledFrame) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = dataset().store();
    const View view = engineView(store.volume(), 2);
    CancelToken token;
    token.cancel();
    RenderOptions options;
    options.cancel = &token;
    auto context = renderer->makeContext();
    RenderResult r = renderOn(*renderer, *context, store, view, options);
    EXPECT_TRUE(r.stats.cancelled);
    EXPECT_FALSE(r.stats.final);
}

TEST(Cancel, APassedDeadlineGivesACancelledFrame) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = dataset().store();
    CancelToken token;
    token.setDeadline(CancelToken::Clock::now() - std::chrono::milliseconds(1));
    RenderOptions options;
    options.cancel = &token;
    auto context = renderer->makeContext();
    RenderResult r = renderOn(*renderer, *context, store, engineView(store.volume(), 3), options);
    EXPECT_TRUE(r.stats.cancelled);
}

TEST(Cancel, ATokenThatIsNeverCancelledChangesNothing) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = dataset().store();
    const View view = engineView(store.volume(), 5);
    CancelToken token;
    token.setDeadline(CancelToken::Clock::now() + std::chrono::hours(1));
    RenderOptions options;
    options.cancel = &token;
    auto context = renderer->makeContext();
    RenderResult r = renderOn(*renderer, *context, store, view, options);
    EXPECT_FALSE(r.stats.cancelled);
    EXPECT_TRUE(sameImage(r.image, renderer->render(store, view).image));
}

// Cancelled from another thread while the frame is loading its bricks (the store's read hook
// cancels it on the first read), as the server cancels a stale frame when newer input arrives.
TEST(Cancel, CancelledWhileLoadingReturnsCancelledAndTheContextRendersOnCorrectly) {
    auto renderer = makeEngineRenderer();
    CancelToken token;
    std::atomic<bool> armed{false};
    StoreOptions so;
    so.beforeRead = [&](std::uint64_t) {
        if (armed) token.cancel();
    };
    PhantomDataset cold{"phantom:ct:80x72x60", 16, so};
    BrickStore& store = cold.store();
    const View view = engineView(store.volume(), 6);
    auto context = renderer->makeContext();
    RenderOptions options;
    options.cancel = &token;
    armed = true; // opened: the next read is a brick's
    RenderResult r = renderOn(*renderer, *context, store, view, options);
    armed = false;
    EXPECT_TRUE(r.stats.cancelled);
    EXPECT_FALSE(r.stats.final);
    // Nothing of the cancelled frame is left behind: the same context renders the same view
    // and another one exactly as a fresh renderer does.
    auto fresh = makeEngineRenderer();
    for (int i : {6, 7})
        EXPECT_TRUE(sameImage(renderOn(*renderer, *context, store, engineView(store.volume(), i)).image,
                              fresh->render(store, engineView(store.volume(), i)).image))
            << "view " << i;
}

} // namespace
} // namespace svr::test
