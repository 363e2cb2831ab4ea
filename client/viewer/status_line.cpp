#include "client/viewer/status_line.h"

#include <cmath>
#include <cstdio>

#include "image/text.h"

namespace svr::client {

namespace {

std::string formatNumber(double v, int decimals) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    std::string s = buffer;
    if (s.find('.') != std::string::npos) { // 8.50 -> 8.5, 8.00 -> 8
        while (s.back() == '0')
            s.pop_back();
        if (s.back() == '.') s.pop_back();
    }
    return s;
}

} // namespace

std::string frameState(const nlohmann::json& header) {
    if (header.value("final", false)) return "FINAL";
    return header.value("kind", "") == "refine" ? "refining" : "interactive";
}

void StatusLine::bytes(std::size_t count, double nowMs) {
    std::lock_guard<std::mutex> lock(mMutex);
    mReceived.emplace_back(nowMs, count);
}

void StatusLine::frameShown(const nlohmann::json& header, double nowMs) {
    mShown.push_back(nowMs);
    mHeader = header;
    const auto time = header.find("clientTime");
    if (time != header.end() && time->is_number()) {
        const double latency = nowMs - time->get<double>();
        if (std::isfinite(latency) && latency >= 0) mLatencyMs = latency;
    }
}

void StatusLine::setConnection(const std::string& text) {
    mConnection = text;
}

void StatusLine::setVolume(const nlohmann::json& volume) {
    mVolume.clear();
    if (!volume.is_object() || !volume.contains("dims") || !volume.contains("spacing")) return;
    const auto& d = volume["dims"];
    const auto& s = volume["spacing"];
    if (!d.is_array() || d.size() != 3 || !s.is_array() || s.size() != 3) return;
    mVolume = d[0].dump() + "x" + d[1].dump() + "x" + d[2].dump() + " voxels";
}

std::string StatusLine::text(double nowMs) {
    const double since = nowMs - kWindowMs;
    while (!mShown.empty() && mShown.front() < since)
        mShown.pop_front();
    std::size_t bytes = 0;
    {
        std::lock_guard<std::mutex> lock(mMutex);
        while (!mReceived.empty() && mReceived.front().first < since)
            mReceived.pop_front();
        for (const auto& r : mReceived)
            bytes += r.second;
    }
    std::string s = std::to_string(mShown.size()) + " fps";
    if (mLatencyMs >= 0) s += " | " + formatNumber(mLatencyMs, 0) + " ms latency";
    if (mHeader.is_object() && !mHeader.empty()) {
        const auto levels = mHeader.value("levels", nlohmann::json::array({0, 0}));
        if (levels.is_array() && levels.size() == 2)
            s += levels[0] == levels[1] ? " | level " + levels[0].dump()
                                        : " | levels " + levels[0].dump() + "-" + levels[1].dump();
        s += " | tau " + formatNumber(mHeader.value("tau", 0.0), 2);
        s += " | " + mHeader.value("method", std::string("?"));
        s += " | " + frameState(mHeader);
        if (!mHeader.value("complete", true)) s += " (bricks missing)";
    }
    s += " | " + formatNumber(double(bytes) / 1024.0, 0) + " kB/s";
    if (mConnection != "open")
        s += " | " + mConnection;
    else if (!mVolume.empty())
        s += " | " + mVolume;
    return s;
}

int StatusLine::barHeight(int scale) {
    return (kGlyphLineHeight + 6) * scale;
}

Image8 StatusLine::render(int width, int scale, double nowMs) {
    Image8 bar;
    bar.width = std::max(1, width);
    bar.height = barHeight(scale);
    bar.rgba.assign(std::size_t(bar.width) * std::size_t(bar.height) * 4, 0);
    fillRect(bar, 0, 0, bar.width, bar.height, {0, 0, 0, 170});
    const std::string line = text(nowMs);
    // FINAL in green, anything else in white: the word says it as well (not colour alone).
    const bool final = line.find("FINAL") != std::string::npos;
    drawText(bar, 4 * scale, 3 * scale, line,
             final ? Rgba8{140, 255, 140, 255} : Rgba8{255, 255, 255, 255}, scale);
    return bar;
}

} // namespace svr::client
