#include "client/viewer/frame_decoder.h"

#include <chrono>

#include "core/error.h"

namespace svr::client {

Image8 decodeFrameImage(const FrameMessage& frame) {
    const auto* data = reinterpret_cast<const std::uint8_t*>(frame.image.data());
    const std::string what = "frame " + frame.header.value("seq", nlohmann::json(0)).dump();
    if (frame.header.value("format", "jpeg") == "png")
        return decodePng(data, frame.image.size(), what);
    return decodeJpeg(data, frame.image.size(), what);
}

FrameDecoder::FrameDecoder(std::function<void()> onDecoded)
    : mOnDecoded(std::move(onDecoded)), mThread([this] { run(); }) {}

FrameDecoder::~FrameDecoder() {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        mStopping = true;
    }
    mWake.notify_one();
    mThread.join();
}

void FrameDecoder::submit(ReceivedFrame frame) {
    {
        std::lock_guard<std::mutex> lock(mMutex);
        if (mPending) ++mDropped;
        mPending = std::move(frame);
    }
    mWake.notify_one();
}

std::optional<DecodedFrame> FrameDecoder::take() {
    std::lock_guard<std::mutex> lock(mMutex);
    std::optional<DecodedFrame> out = std::move(mDone);
    mDone.reset();
    return out;
}

std::uint64_t FrameDecoder::dropped() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mDropped;
}

std::uint64_t FrameDecoder::failed() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mFailed;
}

std::string FrameDecoder::lastError() const {
    std::lock_guard<std::mutex> lock(mMutex);
    return mLastError;
}

void FrameDecoder::run() {
    for (;;) {
        ReceivedFrame frame;
        {
            std::unique_lock<std::mutex> lock(mMutex);
            mWake.wait(lock, [this] { return mStopping || mPending; });
            if (mStopping) return;
            frame = std::move(*mPending);
            mPending.reset();
        }
        const auto start = std::chrono::steady_clock::now();
        DecodedFrame decoded;
        try {
            decoded.image = decodeFrameImage(frame.message);
        } catch (const std::exception& e) {
            std::lock_guard<std::mutex> lock(mMutex);
            ++mFailed;
            mLastError = e.what();
            continue;
        }
        decoded.header = std::move(frame.message.header);
        decoded.receivedMs = frame.receivedMs;
        decoded.decodeMs =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                .count();
        {
            std::lock_guard<std::mutex> lock(mMutex);
            // A decoded frame the window has not taken yet is replaced too: newest wins.
            if (mDone) ++mDropped;
            mDone = std::move(decoded);
        }
        if (mOnDecoded) mOnDecoded();
    }
}

} // namespace svr::client
