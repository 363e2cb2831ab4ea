#include "cuda/brick_pool.h"

#include <algorithm>

namespace svr::cuda {

DeviceBrickPool::DeviceBrickPool(std::size_t slotBytes, std::size_t capacityBytes)
    : mSlotBytes(slotBytes) {
    std::size_t count = std::max<std::size_t>(1, capacityBytes / slotBytes);
    mMemory.reserve(count * slotBytes);
    mSlots.resize(count);
    for (std::size_t i = count; i-- > 0;) mFree.push_back(int(i));
}

int DeviceBrickPool::residentSlot(std::uint64_t key, std::uint64_t frame) {
    std::lock_guard<std::mutex> lock(mMutex);
    auto it = mByKey.find(key);
    if (it == mByKey.end()) return -1;
    Slot& s = mSlots[std::size_t(it->second)];
    s.lastFrame = std::max(s.lastFrame, frame); // a brick still loading is wanted too
    return s.state == State::Resident ? it->second : -1;
}

bool DeviceBrickPool::resident(std::uint64_t key) const {
    std::lock_guard<std::mutex> lock(mMutex);
    auto it = mByKey.find(key);
    return it != mByKey.end() && mSlots[std::size_t(it->second)].state == State::Resident;
}

bool DeviceBrickPool::known(std::uint64_t key) const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mByKey.count(key) != 0;
}

int DeviceBrickPool::reserve(std::uint64_t key, std::uint64_t protectFrom) {
    std::lock_guard<std::mutex> lock(mMutex);
    if (mByKey.count(key)) return -1;
    int slot = -1;
    if (!mFree.empty()) {
        slot = mFree.back();
        mFree.pop_back();
    } else {
        std::uint64_t oldest = protectFrom;
        for (std::size_t i = 0; i < mSlots.size(); ++i) {
            const Slot& s = mSlots[i];
            if (s.state == State::Resident && s.lastFrame < oldest) {
                oldest = s.lastFrame;
                slot = int(i);
            }
        }
        if (slot < 0) return -1;
        mByKey.erase(mSlots[std::size_t(slot)].key);
        --mResident;
    }
    Slot& s = mSlots[std::size_t(slot)];
    s.key = key;
    s.state = State::Loading;
    s.lastFrame = protectFrom;
    mByKey[key] = slot;
    return slot;
}

void DeviceBrickPool::finishLoad(int slot) {
    std::lock_guard<std::mutex> lock(mMutex);
    mSlots[std::size_t(slot)].state = State::Resident;
    ++mResident;
}

void DeviceBrickPool::abortLoad(int slot) {
    std::lock_guard<std::mutex> lock(mMutex);
    Slot& s = mSlots[std::size_t(slot)];
    mByKey.erase(s.key);
    s.state = State::Free;
    mFree.push_back(slot);
}

std::size_t DeviceBrickPool::residentBytes() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mResident * mSlotBytes;
}

void DeviceBrickPool::clear() {
    std::lock_guard<std::mutex> lock(mMutex);
    mByKey.clear();
    mFree.clear();
    for (std::size_t i = mSlots.size(); i-- > 0;) {
        mSlots[i] = Slot{};
        mFree.push_back(int(i));
    }
    mResident = 0;
}

} // namespace svr::cuda
