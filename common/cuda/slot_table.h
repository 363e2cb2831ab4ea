// The bookkeeping of the device brick pool, host code only (so CI tests it without a GPU):
// which brick of which dataset each fixed-size slot holds, a least-recently-used list, and pins.
// A slot is Free, Loading (a loader owns it) or Resident. Resident slots that no frame is
// drawing are on the LRU list; a frame pins the slots it draws, which takes them off the list,
// so eviction (the list's tail) is O(1) and never takes a brick a kernel may be reading.
// Not thread-safe: DeviceBrickPool locks around it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

namespace svr::cuda {

// A brick of a dataset: BrickProvider::datasetId() and BrickKey::pack().
struct PoolKey {
    std::uint64_t dataset = 0;
    std::uint64_t brick = 0;
    bool operator==(const PoolKey& o) const { return dataset == o.dataset && brick == o.brick; }
};
struct PoolKeyHash {
    std::size_t operator()(const PoolKey& k) const {
        return std::hash<std::uint64_t>()(k.brick * 0x9E3779B97F4A7C15ull ^ k.dataset);
    }
};

// What a loaded slot holds, from the brick itself: frames check it against their dataset.
struct SlotInfo {
    int edge = 0;  // voxels per side, without the apron
    int apron = 0; // voxels on each side
};

class SlotTable {
public:
    explicit SlotTable(int slots);

    int count() const { return int(mSlots.size()); }
    std::size_t residentCount() const { return mResident; }

    // The resident slot of `key`, or -1. Marks it (resident or loading) as wanted by `frame`
    // and, when resident, as the most recently used; `pin` also pins it (unpin() once per pin).
    int acquire(const PoolKey& key, std::uint64_t frame, bool pin);
    void unpin(int slot);
    bool known(const PoolKey& key) const; // resident or being loaded

    // A slot to load `key` into: a free one, else the least recently used unpinned resident
    // one if no frame from `protectFrom` on has wanted it. -1 when `key` is known already or no
    // slot can be taken (the working set is larger than the pool).
    int reserve(const PoolKey& key, std::uint64_t protectFrom);
    void finishLoad(int slot, SlotInfo info); // Loading -> Resident
    void abortLoad(int slot);                 // Loading -> Free

    // Frees every slot of `dataset` (none may be loading); pinned ones go when unpinned.
    void forgetDataset(std::uint64_t dataset);
    void clear(); // forget every brick; nothing pinned or loading

    SlotInfo info(int slot) const { return mSlots[std::size_t(slot)].info; }
    const PoolKey& keyOf(int slot) const { return mSlots[std::size_t(slot)].key; }

private:
    enum class State : std::uint8_t { Free, Loading, Resident };
    struct Slot {
        PoolKey key;
        std::uint64_t lastFrame = 0;
        SlotInfo info;
        int pins = 0;
        int prev = -1, next = -1; // LRU links (resident, unpinned); head = most recent
        State state = State::Free;
        bool forgotten = false;   // free it at its last unpin
    };
    void link(int slot);   // at the head
    void unlink(int slot);
    void release(int slot); // -> Free

    std::vector<Slot> mSlots;
    std::vector<int> mFree;
    std::unordered_map<PoolKey, int, PoolKeyHash> mByKey;
    int mHead = -1, mTail = -1;
    std::size_t mResident = 0;
};

} // namespace svr::cuda
