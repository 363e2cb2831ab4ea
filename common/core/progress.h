// A progress bar on stderr for long work: done/total, rate, time left. Quiet when stderr is not
// a terminal unless forced, so logs and tests stay clean; a final summary line is always printed
// by the caller, not by the bar.
#pragma once

#include <chrono>
#include <cstdint>
#include <mutex>
#include <string>

namespace svr {

class ProgressBar {
public:
    // `unit` names what is counted ("MB", "slices"); `scale` divides counts for display.
    ProgressBar(std::string label, std::uint64_t total, std::string unit = "", double scale = 1.0);
    ~ProgressBar();
    ProgressBar(const ProgressBar&) = delete;
    ProgressBar& operator=(const ProgressBar&) = delete;

    void add(std::uint64_t amount); // thread-safe
    void set(std::uint64_t done);   // thread-safe
    void finish();                  // draws 100% and ends the line

    // Global switch: SVR_PROGRESS=0 disables, =1 forces even without a terminal.
    static bool enabled();

private:
    void drawLocked(bool force);

    std::string mLabel;
    std::string mUnit;
    double mScale;
    std::uint64_t mTotal;
    std::uint64_t mDone = 0;
    bool mEnabled;
    bool mFinished = false;
    std::chrono::steady_clock::time_point mStart;
    std::chrono::steady_clock::time_point mLastDraw;
    std::mutex mMutex;
};

} // namespace svr
