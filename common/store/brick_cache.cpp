#include "store/brick_cache.h"

#include <functional>

namespace svr {

BrickCache::BrickCache(std::uint64_t capacityBytes) : mCapacity(capacityBytes) {}

std::uint64_t BrickCache::bytesOf(const Brick& brick) {
    return sizeof(Brick) + brick.payloadBytes();
}

std::size_t BrickCache::KeyHash::operator()(const Key& k) const {
    // Packed keys of one dataset differ mostly in their low (Morton) bits; mixing the dataset
    // in with an odd multiplier keeps two datasets' same keys apart.
    return std::hash<std::uint64_t>()(k.brick ^ (k.dataset * 0x9E3779B97F4A7C15ull));
}

BrickPtr BrickCache::find(std::uint64_t dataset, std::uint64_t packedKey) {
    std::lock_guard<std::mutex> lock(mMutex);
    auto hit = mIndex.find({dataset, packedKey});
    if (hit == mIndex.end()) return nullptr;
    mLru.splice(mLru.begin(), mLru, hit->second);
    return hit->second->brick;
}

void BrickCache::evictLocked(std::list<Entry>::iterator it) {
    mBytes -= it->bytes;
    mIndex.erase(it->key);
    mLru.erase(it);
}

void BrickCache::insert(std::uint64_t dataset, std::uint64_t packedKey, BrickPtr brick) {
    if (!brick) return;
    const std::uint64_t bytes = bytesOf(*brick);
    const Key key{dataset, packedKey};
    std::lock_guard<std::mutex> lock(mMutex);
    auto old = mIndex.find(key);
    if (old != mIndex.end()) evictLocked(old->second);
    if (bytes > mCapacity) return;
    while (mBytes + bytes > mCapacity && !mLru.empty())
        evictLocked(std::prev(mLru.end()));
    mLru.push_front({key, std::move(brick), bytes});
    mIndex.emplace(key, mLru.begin());
    mBytes += bytes;
}

void BrickCache::eraseDataset(std::uint64_t dataset) {
    std::lock_guard<std::mutex> lock(mMutex);
    for (auto it = mLru.begin(); it != mLru.end();) {
        auto here = it++;
        if (here->key.dataset == dataset) evictLocked(here);
    }
}

std::uint64_t BrickCache::bytes() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mBytes;
}

std::size_t BrickCache::count() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mLru.size();
}

} // namespace svr
