// The status line, as the browser viewer's status.js: frames per second and kB/s over the last
// second (so they fall to zero when nothing comes), input-to-frame latency (the client clock
// now minus the frame's clientTime), the levels and tau of the frame on screen, its method,
// and FINAL, refining or interactive; the connection's state while there is no stream. Drawn
// as a bar of the bitmap font (image/text.h) over the bottom of the picture.
#pragma once

#include <deque>
#include <mutex>
#include <string>
#include <utility>

#include <nlohmann/json.hpp>

#include "image/image.h"

namespace svr::client {

class StatusLine {
public:
    static constexpr double kWindowMs = 1000;

    // Any thread: a message of `bytes` arrived (frames and text count towards kB/s).
    void bytes(std::size_t count, double nowMs);
    // The window thread: the frame now on screen.
    void frameShown(const nlohmann::json& header, double nowMs);
    // The connection's state when no frame says more ("connecting", "retrying in 2 s: ...").
    void setConnection(const std::string& text);
    void setVolume(const nlohmann::json& volume); // the ready message's {dims, spacing, kind}

    std::string text(double nowMs);
    // The latency of the newest frame answering an input, or -1.
    double latencyMs() const { return mLatencyMs; }

    // The bar's height in pixels for a font scale (window mode: 2 on HiDPI outputs).
    static int barHeight(int scale);
    // The bar `width` pixels wide: a translucent strip with the text on it.
    Image8 render(int width, int scale, double nowMs);

private:
    std::mutex mMutex; // mReceived only (the network thread adds)
    std::deque<std::pair<double, std::size_t>> mReceived;
    std::deque<double> mShown;
    nlohmann::json mHeader;
    std::string mConnection = "connecting";
    std::string mVolume;
    double mLatencyMs = -1;
};

// "interactive", "refining" or "FINAL" for a frame header.
std::string frameState(const nlohmann::json& header);

} // namespace svr::client
