#include "octree/brick_key.h"

#include <gtest/gtest.h>

#include <random>

namespace svr {

TEST(BrickKey, PackUnpackRoundTrips) {
    std::mt19937 rng(7);
    for (int i = 0; i < 10000; ++i) {
        BrickKey k;
        k.method = Method(rng() % 3);
        k.level = std::uint8_t(rng() % 20);
        k.x = rng() & 0x7ffff;
        k.y = rng() & 0x7ffff;
        k.z = rng() & 0x7ffff;
        ASSERT_EQ(BrickKey::unpack(k.pack()), k);
    }
}

TEST(BrickKey, OrderGroupsMethodThenLevelThenMorton) {
    BrickKey a{Method::Split, 3, 100, 100, 100};
    BrickKey b{Method::Split, 4, 0, 0, 0};
    BrickKey c{Method::Nearest, 0, 0, 0, 0};
    EXPECT_LT(a.pack(), b.pack());
    EXPECT_LT(b.pack(), c.pack());
    // Morton: the 8 children of a 2x2x2 block are consecutive.
    BrickKey first{Method::Linear, 1, 2, 4, 6};
    BrickKey last{Method::Linear, 1, 3, 5, 7};
    EXPECT_EQ(last.pack() - first.pack(), 7u);
}

} // namespace svr
