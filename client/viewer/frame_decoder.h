// Decoding on a thread of its own, newest frame wins: the network thread drops each frame into
// one slot (a frame still waiting there is replaced, and counted), the decoder turns the newest
// into RGBA (libjpeg-turbo; libpng for final frames sent as PNG), and the window takes the
// newest decoded one. Nothing queues, so a slow decoder or window shows fresh frames, never a
// backlog.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "client/core/stream_frame.h"
#include "image/image.h"

namespace svr::client {

struct ReceivedFrame {
    FrameMessage message;
    double receivedMs = 0; // the client clock when it arrived
    std::size_t bytes = 0; // the whole WebSocket message
};

struct DecodedFrame {
    nlohmann::json header;
    Image8 image;
    double receivedMs = 0;
    double decodeMs = 0;
};

class FrameDecoder {
public:
    // `onDecoded` runs on the decoder thread after each frame (wake the window up there).
    explicit FrameDecoder(std::function<void()> onDecoded);
    ~FrameDecoder();
    FrameDecoder(const FrameDecoder&) = delete;
    FrameDecoder& operator=(const FrameDecoder&) = delete;

    // Any thread: the frame to decode next, replacing one not yet started.
    void submit(ReceivedFrame frame);
    // The newest decoded frame, if one came since the last call.
    std::optional<DecodedFrame> take();

    std::uint64_t dropped() const; // replaced before decoding
    std::uint64_t failed() const;  // images that did not decode
    std::string lastError() const;

private:
    void run();

    std::function<void()> mOnDecoded;
    mutable std::mutex mMutex;
    std::condition_variable mWake;
    std::optional<ReceivedFrame> mPending;
    std::optional<DecodedFrame> mDone;
    std::uint64_t mDropped = 0, mFailed = 0;
    std::string mLastError;
    bool mStopping = false;
    std::thread mThread;
};

// The frame's image as RGBA: JPEG or PNG by the header's "format". Throws svr::Error.
Image8 decodeFrameImage(const FrameMessage& frame);

} // namespace svr::client
