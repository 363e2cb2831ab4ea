// The device brick pool: fixed-size slots in one device allocation, each holding one decoded
// brick, looked up by BrickKey::pack(). Slots are Free, Loading (a loader owns it) or Resident.
// Eviction takes the least recently used resident slot that no frame from `protectFrom` on has
// used, so a frame never loses a brick it is drawing. Thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <unordered_map>
#include <vector>

#include "cuda/device_buffer.h"

namespace svr::cuda {

class DeviceBrickPool {
public:
    // Slots of `slotBytes` each, as many as fit in `capacityBytes` (at least one).
    DeviceBrickPool(std::size_t slotBytes, std::size_t capacityBytes);

    int slotCount() const { return int(mSlots.size()); }
    std::size_t slotBytes() const { return mSlotBytes; }

    // The resident slot of `key`, or -1; marks the slot (resident or loading) used by `frame`.
    int residentSlot(std::uint64_t key, std::uint64_t frame);
    bool resident(std::uint64_t key) const;
    bool known(std::uint64_t key) const; // resident or being loaded

    // A slot to load `key` into: free, or evicted as above. -1 when the key is already known or
    // no slot can be evicted (the frame's working set is larger than the pool).
    int reserve(std::uint64_t key, std::uint64_t protectFrom);
    void finishLoad(int slot); // the upload has completed: the slot becomes Resident
    void abortLoad(int slot);  // the load failed: the slot is Free again

    void* slotPointer(int slot) const { return mMemory.data() + std::size_t(slot) * mSlotBytes; }
    std::size_t residentBytes() const;
    void clear(); // forget every brick (a new dataset); no load may be in flight

private:
    enum class State : std::uint8_t { Free, Loading, Resident };
    struct Slot {
        std::uint64_t key = 0;
        std::uint64_t lastFrame = 0;
        State state = State::Free;
    };

    std::size_t mSlotBytes;
    DeviceBuffer<char> mMemory;
    mutable std::mutex mMutex;
    std::vector<Slot> mSlots;
    std::vector<int> mFree;
    std::unordered_map<std::uint64_t, int> mByKey;
    std::size_t mResident = 0;
};

} // namespace svr::cuda
