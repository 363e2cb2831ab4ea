#include "core/progress.h"

#include <cstdio>
#include <cstdlib>
#include <unistd.h>

namespace svr {

bool ProgressBar::enabled() {
    const char* env = std::getenv("SVR_PROGRESS");
    if (env && env[0] == '0') return false;
    if (env && env[0] == '1') return true;
    return isatty(fileno(stderr)) != 0;
}

ProgressBar::ProgressBar(std::string label, std::uint64_t total, std::string unit, double scale)
    : mLabel(std::move(label)), mUnit(std::move(unit)), mScale(scale > 0 ? scale : 1.0),
      mTotal(total), mEnabled(enabled()), mStart(std::chrono::steady_clock::now()),
      mLastDraw(mStart) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::add(std::uint64_t amount) {
    std::lock_guard<std::mutex> lock(mMutex);
    mDone += amount;
    drawLocked(false);
}

void ProgressBar::set(std::uint64_t done) {
    std::lock_guard<std::mutex> lock(mMutex);
    mDone = done;
    drawLocked(false);
}

void ProgressBar::finish() {
    std::lock_guard<std::mutex> lock(mMutex);
    if (mFinished) return;
    mFinished = true;
    if (!mEnabled) return;
    mDone = mTotal;
    drawLocked(true);
    std::fputc('\n', stderr);
}

void ProgressBar::drawLocked(bool force) {
    if (!mEnabled || (mFinished && !force)) return;
    auto now = std::chrono::steady_clock::now();
    if (!force && now - mLastDraw < std::chrono::milliseconds(100)) return;
    mLastDraw = now;
    double elapsed = std::chrono::duration<double>(now - mStart).count();
    double fraction = mTotal ? double(mDone) / double(mTotal) : 1.0;
    if (fraction > 1.0) fraction = 1.0;
    const int width = 30;
    int filled = int(fraction * width);
    char bar[width + 1];
    for (int i = 0; i < width; ++i) bar[i] = i < filled ? '#' : '-';
    bar[width] = 0;
    double rate = elapsed > 0 ? double(mDone) / mScale / elapsed : 0.0;
    double left = (rate > 0 && fraction < 1.0) ? (double(mTotal - mDone) / mScale) / rate : 0.0;
    std::fprintf(stderr, "\r%s [%s] %5.1f%%  %.1f %s/s  %.0fs left   ", mLabel.c_str(), bar,
                 fraction * 100.0, rate, mUnit.c_str(), left);
    std::fflush(stderr);
}

} // namespace svr
