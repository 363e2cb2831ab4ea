// hashBytes: every length (the word loop and both tails), every single-bit change and every
// swap of two bytes gives another hash; the same bytes give the same hash.
#include "core/hash.h"

#include <gtest/gtest.h>

#include <random>
#include <set>
#include <vector>

namespace svr {

TEST(Hash, BytesHashSeesEveryBitAndLength) {
    std::mt19937 rng(5);
    std::vector<std::uint8_t> data(64);
    for (auto& b : data) b = std::uint8_t(rng());
    std::set<std::uint64_t> byLength;
    for (std::size_t n = 0; n <= data.size(); ++n) {
        const std::uint64_t h = hashBytes(data.data(), n);
        EXPECT_EQ(h, hashBytes(data.data(), n));
        byLength.insert(h);
        std::vector<std::uint8_t> copy(data.begin(), data.begin() + std::ptrdiff_t(n));
        for (std::size_t i = 0; i < n; ++i)
            for (int bit = 0; bit < 8; ++bit) {
                copy[i] = std::uint8_t(copy[i] ^ (1u << bit));
                ASSERT_NE(hashBytes(copy.data(), n), h) << "length " << n << " byte " << i << " bit " << bit;
                copy[i] = std::uint8_t(copy[i] ^ (1u << bit));
            }
        for (std::size_t i = 0; i + 1 < n; ++i) {
            if (copy[i] == copy[i + 1]) continue;
            std::swap(copy[i], copy[i + 1]);
            ASSERT_NE(hashBytes(copy.data(), n), h) << "length " << n << " swap at " << i;
            std::swap(copy[i], copy[i + 1]);
        }
    }
    EXPECT_EQ(byLength.size(), data.size() + 1); // zero-padding a tail is not the same bytes
    const std::vector<std::uint8_t> zeros(24, 0);
    std::set<std::uint64_t> zeroLengths;
    for (std::size_t n = 0; n <= zeros.size(); ++n) zeroLengths.insert(hashBytes(zeros.data(), n));
    EXPECT_EQ(zeroLengths.size(), zeros.size() + 1);
}

} // namespace svr
