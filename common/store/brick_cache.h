// Decoded bricks kept in host memory under one byte budget, least recently used out first.
// Any number of BrickStores may share one (StoreOptions::cache), so a server that serves many
// datasets holds one budget for all of them; each store keys its bricks by its dataset id.
#pragma once

#include <cstddef>
#include <cstdint>
#include <list>
#include <mutex>
#include <unordered_map>

#include "octree/brick.h"

namespace svr {

class BrickCache {
public:
    explicit BrickCache(std::uint64_t capacityBytes);
    BrickCache(const BrickCache&) = delete;
    BrickCache& operator=(const BrickCache&) = delete;

    // The cached brick, now the most recently used; nullptr when it is not cached. Thread-safe.
    BrickPtr find(std::uint64_t dataset, std::uint64_t packedKey);
    // Keeps `brick` as the most recently used, evicting the least recently used bricks of any
    // dataset until the total fits; a brick larger than the whole budget is not kept.
    void insert(std::uint64_t dataset, std::uint64_t packedKey, BrickPtr brick);
    // Drops every brick of `dataset` (its store is closing).
    void eraseDataset(std::uint64_t dataset);

    std::uint64_t capacityBytes() const { return mCapacity; }
    std::uint64_t bytes() const; // decoded bytes held now, never above capacityBytes()
    std::size_t count() const;   // bricks held now

    // What a brick costs the budget: the Brick and its voxel arrays.
    static std::uint64_t bytesOf(const Brick& brick);

private:
    struct Key {
        std::uint64_t dataset, brick;
        bool operator==(const Key& o) const { return dataset == o.dataset && brick == o.brick; }
    };
    struct KeyHash {
        std::size_t operator()(const Key& k) const;
    };
    struct Entry {
        Key key;
        BrickPtr brick;
        std::uint64_t bytes;
    };
    void evictLocked(std::list<Entry>::iterator it);

    const std::uint64_t mCapacity;
    mutable std::mutex mMutex;
    std::list<Entry> mLru; // most recent first
    std::unordered_map<Key, std::list<Entry>::iterator, KeyHash> mIndex;
    std::uint64_t mBytes = 0;
};

} // namespace svr
