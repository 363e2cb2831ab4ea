// The device brick pool: fixed-size slots in one device allocation, each holding one decoded
// brick of some dataset, shared by every session of a renderer. The bookkeeping (LRU, pins,
// which dataset's brick a slot holds) is a SlotTable; this class adds the device memory and a
// mutex. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include "cuda/device_buffer.h"
#include "cuda/slot_table.h"

namespace svr::cuda {

class DeviceBrickPool {
public:
    // Slots of `slotBytes` each, as many as fit in `capacityBytes` (at least one).
    DeviceBrickPool(std::size_t slotBytes, std::size_t capacityBytes);

    int slotCount() const { return mSlotCount; }
    std::size_t slotBytes() const { return mSlotBytes; }
    std::size_t capacityBytes() const { return std::size_t(mSlotCount) * mSlotBytes; }

    // SlotTable::acquire under the lock; see there.
    int acquire(const PoolKey& key, std::uint64_t frame, bool pin);
    void unpin(const std::vector<int>& slots);
    bool known(const PoolKey& key) const;
    int reserve(const PoolKey& key, std::uint64_t protectFrom);
    void finishLoad(int slot, SlotInfo info);
    void abortLoad(int slot);
    void forgetDataset(std::uint64_t dataset);
    SlotInfo info(int slot) const;

    void* slotPointer(int slot) const { return mMemory.data() + std::size_t(slot) * mSlotBytes; }
    std::size_t residentBytes() const;

private:
    std::size_t mSlotBytes;
    int mSlotCount;
    DeviceBuffer<char> mMemory;
    mutable std::mutex mMutex;
    SlotTable mTable;
};

} // namespace svr::cuda
