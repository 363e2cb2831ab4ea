// Fixtures of the engine tests: phantom datasets built by the real builder into temporary
// directories and opened as real Berkeley DB stores, the backend under test, and views.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <unistd.h>

#include "builder/octree_builder.h"
#include "phantoms/phantom.h"
#include "render/renderer.h"
#include "store/brick_store.h"

namespace svr::test {

// The backend under test: cpu, or the one SVR_TEST_BACKEND names ("cuda" on the GPU machine).
inline std::unique_ptr<Renderer> makeEngineRenderer() {
    const char* backend = std::getenv("SVR_TEST_BACKEND");
    return makeRenderer(backend && *backend ? backend : "cpu", 2);
}

// A dataset built from a phantom spec into a fresh temporary directory, removed at the end.
class PhantomDataset {
public:
    explicit PhantomDataset(const std::string& spec, int brickEdge = 16, StoreOptions store = {}) {
        static int counter = 0;
        mDir = (std::filesystem::temp_directory_path() /
                ("svr-engine-" + std::to_string(::getpid()) + "-" + std::to_string(counter++)))
                   .string();
        std::filesystem::remove_all(mDir);
        PhantomPtr phantom = createPhantomFromSpec(spec);
        BuildOptions options;
        options.brickEdge = brickEdge;
        options.showProgress = false;
        options.threads = 2;
        buildDataset(*phantom, mDir, options);
        reopen(std::move(store));
    }
    ~PhantomDataset() {
        mStore.reset();
        std::error_code ec;
        std::filesystem::remove_all(mDir, ec);
    }
    void reopen(StoreOptions options = {}) { mStore = BrickStore::open(mDir, std::move(options)); }
    BrickStore& store() { return *mStore; }
    std::shared_ptr<BrickStore> shared() { return mStore; }
    const std::string& dir() const { return mDir; }

private:
    std::string mDir;
    std::shared_ptr<BrickStore> mStore;
};

// View number i of a deterministic set: orbit angles and methods vary with i.
inline View engineView(const VolumeInfo& volume, int i, int width = 96, int height = 72) {
    View v = orbitView(volume, float(37 * i % 360), float((i * 23) % 100 - 50), 1.f + 0.05f * float(i % 3));
    v.width = width;
    v.height = height;
    v.method = Method(i % kMethodCount);
    v.tolerance = float(1 << (i % 4));
    return v;
}

inline ::testing::AssertionResult sameImage(const RenderImage& a, const RenderImage& b) {
    if (a.width != b.width || a.height != b.height)
        return ::testing::AssertionFailure() << "sizes differ";
    for (std::size_t i = 0; i < a.rgba.size(); ++i)
        if (a.rgba[i] != b.rgba[i])
            return ::testing::AssertionFailure()
                   << "byte " << i << " differs: " << int(a.rgba[i]) << " vs " << int(b.rgba[i]);
    return ::testing::AssertionSuccess();
}

// Renders `view` on `context` into a fresh RGBA image.
inline RenderResult renderOn(Renderer& renderer, FrameContext& context, BrickProvider& provider,
                             const View& view, const RenderOptions& options = {}) {
    return renderer.renderImage(context, provider, view, options);
}

} // namespace svr::test
