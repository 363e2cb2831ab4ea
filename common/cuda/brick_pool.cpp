#include "cuda/brick_pool.h"

#include <algorithm>

namespace svr::cuda {

namespace {
int slotsFor(std::size_t slotBytes, std::size_t capacityBytes) {
    return int(std::max<std::size_t>(1, capacityBytes / slotBytes));
}
} // namespace

DeviceBrickPool::DeviceBrickPool(std::size_t slotBytes, std::size_t capacityBytes)
    : mSlotBytes(slotBytes), mSlotCount(slotsFor(slotBytes, capacityBytes)), mTable(mSlotCount) {
    mMemory.reserve(std::size_t(mSlotCount) * slotBytes);
}

int DeviceBrickPool::acquire(const PoolKey& key, std::uint64_t frame, bool pin) {
    std::lock_guard<std::mutex> lock(mMutex);
    return mTable.acquire(key, frame, pin);
}

void DeviceBrickPool::unpin(const std::vector<int>& slots) {
    std::lock_guard<std::mutex> lock(mMutex);
    for (int s : slots)
        mTable.unpin(s);
}

bool DeviceBrickPool::known(const PoolKey& key) const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mTable.known(key);
}

int DeviceBrickPool::reserve(const PoolKey& key, std::uint64_t protectFrom) {
    std::lock_guard<std::mutex> lock(mMutex);
    return mTable.reserve(key, protectFrom);
}

void DeviceBrickPool::finishLoad(int slot, SlotInfo info) {
    std::lock_guard<std::mutex> lock(mMutex);
    mTable.finishLoad(slot, info);
}

void DeviceBrickPool::abortLoad(int slot) {
    std::lock_guard<std::mutex> lock(mMutex);
    mTable.abortLoad(slot);
}

void DeviceBrickPool::forgetDataset(std::uint64_t dataset) {
    std::lock_guard<std::mutex> lock(mMutex);
    mTable.forgetDataset(dataset);
}

SlotInfo DeviceBrickPool::info(int slot) const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mTable.info(slot);
}

std::size_t DeviceBrickPool::residentBytes() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mTable.residentCount() * mSlotBytes;
}

} // namespace svr::cuda
