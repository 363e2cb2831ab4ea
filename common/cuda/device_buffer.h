// Owning wrappers for device and pinned host memory (svr::cuda): freed on destruction, grown
// on demand, never copied. Pointers are named d_ / h_ where they are used.
#pragma once

#include <cstddef>
#include <utility>

#include "cuda/cuda_check.h"

namespace svr::cuda {

template <typename T>
class DeviceBuffer {
public:
    DeviceBuffer() = default;
    explicit DeviceBuffer(std::size_t count) { reserve(count); }
    ~DeviceBuffer() { release(); }
    DeviceBuffer(const DeviceBuffer&) = delete;
    DeviceBuffer& operator=(const DeviceBuffer&) = delete;
    DeviceBuffer(DeviceBuffer&& o) noexcept { *this = std::move(o); }
    DeviceBuffer& operator=(DeviceBuffer&& o) noexcept {
        std::swap(mData, o.mData);
        std::swap(mCapacity, o.mCapacity);
        return *this;
    }

    // Ensures room for `count` elements; old contents are not kept.
    void reserve(std::size_t count) {
        if (count <= mCapacity) return;
        release();
        SVR_CUDA_CHECK(cudaMalloc(reinterpret_cast<void**>(&mData), count * sizeof(T)));
        mCapacity = count;
    }
    void release() {
        if (mData) cudaFree(mData);
        mData = nullptr;
        mCapacity = 0;
    }
    T* data() const { return mData; }
    std::size_t capacity() const { return mCapacity; }

private:
    T* mData = nullptr;
    std::size_t mCapacity = 0;
};

// Page-locked host memory, so cudaMemcpyAsync really is asynchronous.
class PinnedBuffer {
public:
    explicit PinnedBuffer(std::size_t bytes) : mBytes(bytes) {
        SVR_CUDA_CHECK(cudaMallocHost(&mData, bytes));
    }
    ~PinnedBuffer() {
        if (mData) cudaFreeHost(mData);
    }
    PinnedBuffer(const PinnedBuffer&) = delete;
    PinnedBuffer& operator=(const PinnedBuffer&) = delete;
    void* data() const { return mData; }
    std::size_t bytes() const { return mBytes; }

private:
    void* mData = nullptr;
    std::size_t mBytes = 0;
};

} // namespace svr::cuda
