#include "cuda/slot_table.h"

#include <algorithm>

namespace svr::cuda {

SlotTable::SlotTable(int slots) : mSlots(std::size_t(std::max(1, slots))) {
    for (int i = count(); i-- > 0;)
        mFree.push_back(i);
}

void SlotTable::link(int i) {
    Slot& s = mSlots[std::size_t(i)];
    s.prev = -1;
    s.next = mHead;
    if (mHead >= 0) mSlots[std::size_t(mHead)].prev = i;
    mHead = i;
    if (mTail < 0) mTail = i;
}

void SlotTable::unlink(int i) {
    Slot& s = mSlots[std::size_t(i)];
    if (s.prev >= 0)
        mSlots[std::size_t(s.prev)].next = s.next;
    else
        mHead = s.next;
    if (s.next >= 0)
        mSlots[std::size_t(s.next)].prev = s.prev;
    else
        mTail = s.prev;
    s.prev = s.next = -1;
}

void SlotTable::release(int i) {
    Slot& s = mSlots[std::size_t(i)];
    if (s.state == State::Resident) --mResident;
    auto it = mByKey.find(s.key);
    if (it != mByKey.end() && it->second == i) mByKey.erase(it); // a forgotten key may be back

    s = Slot{};
    mFree.push_back(i);
}

int SlotTable::acquire(const PoolKey& key, std::uint64_t frame, bool pin) {
    auto it = mByKey.find(key);
    if (it == mByKey.end()) return -1;
    const int i = it->second;
    Slot& s = mSlots[std::size_t(i)];
    s.lastFrame = std::max(s.lastFrame, frame); // a brick still loading is wanted too
    if (s.state != State::Resident) return -1;
    if (s.pins == 0) unlink(i);
    if (pin) ++s.pins;
    if (s.pins == 0) link(i);
    return i;
}

void SlotTable::unpin(int i) {
    Slot& s = mSlots[std::size_t(i)];
    if (s.pins <= 0) return;
    if (--s.pins > 0) return;
    if (s.forgotten)
        release(i);
    else
        link(i);
}

bool SlotTable::known(const PoolKey& key) const {
    return mByKey.count(key) != 0;
}

int SlotTable::reserve(const PoolKey& key, std::uint64_t protectFrom) {
    if (mByKey.count(key)) return -1;
    int i = -1;
    if (!mFree.empty()) {
        i = mFree.back();
        mFree.pop_back();
    } else {
        if (mTail < 0 || mSlots[std::size_t(mTail)].lastFrame >= protectFrom) return -1;
        i = mTail;
        unlink(i);
        mByKey.erase(mSlots[std::size_t(i)].key);
        --mResident;
    }
    Slot& s = mSlots[std::size_t(i)];
    s = Slot{};
    s.key = key;
    s.state = State::Loading;
    s.lastFrame = protectFrom;
    mByKey[key] = i;
    return i;
}

void SlotTable::finishLoad(int i, SlotInfo info) {
    Slot& s = mSlots[std::size_t(i)];
    if (s.state != State::Loading) return;
    s.state = State::Resident;
    s.info = info;
    ++mResident;
    link(i);
}

void SlotTable::abortLoad(int i) {
    if (mSlots[std::size_t(i)].state == State::Loading) release(i);
}

void SlotTable::forgetDataset(std::uint64_t dataset) {
    for (int i = 0; i < count(); ++i) {
        Slot& s = mSlots[std::size_t(i)];
        if (s.state != State::Resident || s.key.dataset != dataset) continue;
        if (s.pins > 0) {
            s.forgotten = true;
            mByKey.erase(s.key); // no new frame finds it
            continue;
        }
        unlink(i);
        release(i);
    }
}

void SlotTable::clear() {
    mByKey.clear();
    mFree.clear();
    for (int i = count(); i-- > 0;) {
        mSlots[std::size_t(i)] = Slot{};
        mFree.push_back(i);
    }
    mHead = mTail = -1;
    mResident = 0;
}

} // namespace svr::cuda
