#include "loadtest/recorder.h"

#include <algorithm>
#include <chrono>

#include "image/image.h"

namespace svr::loadtest {

using nlohmann::json;

namespace {

// A view this long after the burst's last input starts a new burst even without "start".
constexpr double kBurstGapMs = 500;

FrameKind kindOf(const std::string& kind) {
    if (kind == "final") return FrameKind::Final;
    if (kind == "refine") return FrameKind::Refine;
    return FrameKind::Interactive;
}

double numberOr(const json& j, const char* key, double fallback) {
    auto it = j.find(key);
    return it != j.end() && it->is_number() ? it->get<double>() : fallback;
}

// Decodes the frame's image; the time taken, and an error line or "".
double decodeImage(const client::FrameMessage& m, std::string& error) {
    const auto start = Clock::now();
    const json& h = m.header;
    try {
        const auto* bytes = reinterpret_cast<const std::uint8_t*>(m.image.data());
        const Image8 image = h.value("format", "jpeg") == "png"
                                 ? decodePng(bytes, m.image.size(), "frame")
                                 : decodeJpeg(bytes, m.image.size(), "frame");
        if (image.width != h.value("width", -1) || image.height != h.value("height", -1))
            error = "frame " + h.value("seq", json(0)).dump() + ": the image is " +
                    std::to_string(image.width) + "x" + std::to_string(image.height) +
                    ", not the header's size";
    } catch (const std::exception& e) {
        error = e.what();
    }
    return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

} // namespace

const char* toString(FrameKind kind) {
    switch (kind) {
    case FrameKind::Interactive:
        return "interactive";
    case FrameKind::Refine:
        return "refine";
    case FrameKind::Final:
        return "final";
    }
    return "?";
}

void SessionRecorder::helloSent(double now) {
    mSentMs.assign(1, now);
    mBurstOf.assign(1, -1);
    mAnswered.assign(1, false);
    mFinalForLast = false;
}

void SessionRecorder::interactionStart(double now) {
    mResult.bursts.push_back({now, now, 0, 0, -1});
    mInBurst = true;
}

std::uint64_t SessionRecorder::viewSent(double now) {
    auto& bursts = mResult.bursts;
    if (!mInBurst || bursts.empty() ||
        (bursts.back().inputs > 0 && now - bursts.back().lastInputMs > kBurstGapMs))
        interactionStart(now);
    ++mSeq;
    mSentMs.push_back(now);
    mBurstOf.push_back(int(bursts.size()) - 1);
    mAnswered.push_back(false);
    BurstRecord& b = bursts.back();
    b.lastInputMs = now;
    b.lastSeq = mSeq;
    ++b.inputs;
    ++mResult.inputsSent;
    mFinalForLast = false;
    return mSeq;
}

bool SessionRecorder::isFinal(const client::FrameMessage& frame) {
    return frame.header.value("final", false);
}

std::string SessionRecorder::frameArrived(const client::FrameMessage& m, std::size_t bytes,
                                          double now, bool measured, bool decode) {
    const json& h = m.header;
    if (!h.contains("seq") || !h["seq"].is_number_unsigned() || !h.contains("input") ||
        !h["input"].is_number_unsigned())
        return "a frame header without seq or input: " + h.dump().substr(0, 200);
    const std::uint64_t seq = h["seq"].get<std::uint64_t>(),
                        input = h["input"].get<std::uint64_t>();
    if (input > mSeq) return "a frame answers input " + std::to_string(input) + ", never sent";
    const bool final = isFinal(m);
    if (seq > mLastFrameSeq + 1 && measured) mResult.framesDropped += seq - mLastFrameSeq - 1;
    mLastFrameSeq = std::max(mLastFrameSeq, seq);
    if (input == mSeq && final) mFinalForLast = true;
    if (!measured) return "";
    FrameRecord f;
    f.arrivalMs = now;
    f.seq = seq;
    f.input = input;
    f.kind = kindOf(h.value("kind", ""));
    f.bytes = bytes;
    f.renderMs = numberOr(h, "renderMs", 0);
    f.encodeMs = numberOr(h, "encodeMs", 0);
    f.queueMs = numberOr(h, "queueMs", 0);
    f.tau = float(numberOr(h, "tau", 0));
    if (input > 0) {
        f.latencyMs = now - mSentMs[input];
        f.burst = mBurstOf[input];
        if (!mAnswered[input]) {
            mAnswered[input] = true;
            ++mResult.inputsAnswered;
        }
        BurstRecord& b = mResult.bursts[std::size_t(f.burst)];
        if (final && b.lastSeq == input && b.finalMs < 0) b.finalMs = now;
    }
    mResult.bytesReceived += bytes;
    if (decode && !m.image.empty()) {
        std::string error;
        f.decodeMs = decodeImage(m, error);
        if (!error.empty()) mResult.errors.push_back({now, "decode", error});
    }
    mResult.frames.push_back(f);
    return "";
}

} // namespace svr::loadtest
