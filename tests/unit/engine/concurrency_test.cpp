// Many sessions on one renderer: frames of different contexts run at once, on one dataset and
// on two, and every image is bit-identical to the same view rendered alone. forget() and a
// dataset's release while frames are in flight leave the other frames intact.
#include <atomic>
#include <thread>
#include <vector>

#include "engine_test_util.h"

namespace svr::test {
namespace {

struct Fixture {
    PhantomDataset ct{"phantom:ct:80x72x60"};
    PhantomDataset labels{"phantom:labels:64x64x64"};
};

Fixture& fixture() {
    static Fixture f;
    return f;
}

TEST(Concurrency, EightSessionsOnOneDatasetMatchTheSameViewsRenderedAlone) {
    auto renderer = makeEngineRenderer();
    BrickStore& store = fixture().ct.store();
    constexpr int kThreads = 8, kFrames = 6;
    std::vector<RenderResult> alone;
    for (int i = 0; i < kThreads * kFrames; ++i) alone.push_back(renderer->render(store, engineView(store.volume(), i)));
    std::vector<RenderResult> together(alone.size());
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            auto context = renderer->makeContext();
            for (int f = 0; f < kFrames; ++f) {
                const int i = f * kThreads + t;
                together[std::size_t(i)] = renderOn(*renderer, *context, store, engineView(store.volume(), i));
            }
        });
    for (auto& th : threads) th.join();
    for (std::size_t i = 0; i < alone.size(); ++i) {
        EXPECT_TRUE(sameImage(alone[i].image, together[i].image)) << "view " << i;
        EXPECT_TRUE(together[i].stats.final) << "view " << i;
    }
}

TEST(Concurrency, SessionsOnTwoDatasetsMatchTheSameViewsRenderedAlone) {
    auto renderer = makeEngineRenderer();
    BrickStore* stores[2] = {&fixture().ct.store(), &fixture().labels.store()};
    constexpr int kThreads = 8, kFrames = 4;
    auto providerOf = [&](int i) -> BrickStore& { return *stores[(i / 3) % 2]; };
    std::vector<RenderResult> alone;
    for (int i = 0; i < kThreads * kFrames; ++i)
        alone.push_back(renderer->render(providerOf(i), engineView(providerOf(i).volume(), i)));
    std::vector<RenderResult> together(alone.size());
    std::vector<std::thread> threads;
    for (int t = 0; t < kThreads; ++t)
        threads.emplace_back([&, t] {
            auto context = renderer->makeContext(); // one session switching datasets too
            for (int f = 0; f < kFrames; ++f) {
                const int i = f * kThreads + t;
                BrickStore& s = providerOf(i);
                together[std::size_t(i)] = renderOn(*renderer, *context, s, engineView(s.volume(), i));
            }
        });
    for (auto& th : threads) th.join();
    for (std::size_t i = 0; i < alone.size(); ++i)
        EXPECT_TRUE(sameImage(alone[i].image, together[i].image)) << "view " << i;
}

TEST(Concurrency, ForgetAndReleaseWhileFramesAreInFlight) {
    auto renderer = makeEngineRenderer();
    BrickStore& steady = fixture().ct.store();
    auto doomed = std::make_unique<PhantomDataset>("phantom:labels:48x40x36");
    std::shared_ptr<BrickStore> doomedStore = doomed->shared();
    const View steadyView = engineView(steady.volume(), 1);
    const RenderResult steadyAlone = renderer->render(steady, steadyView);
    std::vector<RenderResult> doomedAlone;
    for (int i = 0; i < 16; ++i)
        doomedAlone.push_back(renderer->render(*doomedStore, engineView(doomedStore->volume(), i)));
    std::atomic<bool> stop{false};
    std::atomic<int> wrong{0}, frames{0}, doomedWrong{0};
    std::vector<std::thread> threads;
    for (int t = 0; t < 3; ++t)
        threads.emplace_back([&] {
            auto context = renderer->makeContext();
            while (!stop) {
                if (!sameImage(renderOn(*renderer, *context, steady, steadyView).image, steadyAlone.image)) ++wrong;
                ++frames;
            }
        });
    // Sessions on the doomed dataset hold it (as the server's sessions hold a registry's
    // dataset), so releasing it here frees it after their last frame.
    for (int t = 0; t < 2; ++t)
        threads.emplace_back([&, held = doomedStore, t]() mutable {
            auto context = renderer->makeContext();
            for (int f = 0; f < 8; ++f) {
                const int i = t * 8 + f;
                RenderResult r = renderOn(*renderer, *context, *held, engineView(held->volume(), i));
                if (!sameImage(r.image, doomedAlone[std::size_t(i)].image)) ++doomedWrong;
                renderer->forget(*held); // forget mid-stream: the next frame loads again
            }
            renderer->forget(*held);
            held.reset();
        });
    doomedStore.reset();
    for (std::size_t t = 3; t < threads.size(); ++t) threads[t].join();
    stop = true;
    for (std::size_t t = 0; t < 3; ++t) threads[t].join();
    EXPECT_EQ(wrong.load(), 0);
    EXPECT_EQ(doomedWrong.load(), 0);
    doomed.reset(); // the directory goes; the steady dataset still renders as before
    EXPECT_TRUE(sameImage(renderer->render(steady, steadyView).image, steadyAlone.image));
}

} // namespace
} // namespace svr::test
