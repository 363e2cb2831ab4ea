// The bookkeeping of one stream session, apart from its networking: the send time and burst of
// every input, the frames that answer them (latency, kind, bytes, the server's times, the
// client's decode), bursts and their final frames, dropped frames. Used on the session's strand.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "client/core/camera_path.h"
#include "client/core/stream_frame.h"
#include "loadtest/results.h"

namespace svr::loadtest {

class SessionRecorder {
public:
    explicit SessionRecorder(SessionResult& result) : mResult(result) {}

    // Input 0 is the hello (its frames are the warm-up, not recorded).
    void helloSent(double now);
    // What a path step sends, in order: "start" opens a burst; a view is the next input (it opens
    // a burst too after an "end" or a pause); "end" closes the burst. Returns the view's seq.
    void interactionStart(double now);
    std::uint64_t viewSent(double now);
    void interactionEnd() { mInBurst = false; }
    bool inBurst() const { return mInBurst; }
    std::uint64_t lastInput() const { return mSeq; }
    // The last input sent has had its final frame (the hello's, before any view).
    bool finalForLast() const { return mFinalForLast; }

    // A frame: checked (a one-line protocol error, or ""), then recorded when `measured`
    // (after the warm-up). `decode`: decode the image and time it.
    std::string frameArrived(const client::FrameMessage& frame, std::size_t bytes, double now,
                             bool measured, bool decode);
    // Frame headers of the hello's warm-up: final?
    static bool isFinal(const client::FrameMessage& frame);

    // A new connection (a reconnect): the server's frame numbers start again.
    void connectionRestarted() { mLastFrameSeq = 0; }

    void finish() { mResult.inputSentMs = mSentMs; }

private:
    SessionResult& mResult;
    bool mInBurst = false;
    std::uint64_t mSeq = 0;
    std::vector<double> mSentMs; // by seq
    std::vector<int> mBurstOf;   // by seq
    std::vector<bool> mAnswered; // by seq
    std::uint64_t mLastFrameSeq = 0;
    bool mFinalForLast = true;
};

} // namespace svr::loadtest
