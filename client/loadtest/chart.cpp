#include "loadtest/chart.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "client/core/latency_stats.h"
#include "image/text.h"

namespace svr::loadtest {

namespace {

using nlohmann::json;

const Rgba8 kWhite{255, 255, 255, 255}, kInk{30, 30, 30, 255}, kGrid{225, 225, 225, 255};
const Rgba8 kPalette[] = {{31, 119, 180, 255},  {255, 127, 14, 255},  {44, 160, 44, 255},
                          {214, 39, 40, 255},   {148, 103, 189, 255}, {140, 86, 75, 255},
                          {227, 119, 194, 255}, {127, 127, 127, 255}};
const Rgba8 kFinal{20, 20, 20, 255};
constexpr int kFont = 2; // the font's scale: 12x16-pixel cells

Image8 blankImage(int w, int h) {
    Image8 image;
    image.width = w;
    image.height = h;
    image.rgba.assign(std::size_t(w) * std::size_t(h) * 4, 255);
    return image;
}

std::string format(double v) {
    char buffer[32];
    if (std::fabs(v) >= 100 || v == std::floor(v))
        std::snprintf(buffer, sizeof buffer, "%.0f", v);
    else
        std::snprintf(buffer, sizeof buffer, "%.1f", v);
    return buffer;
}

// A tick step of 1, 2 or 5 times a power of ten giving about `count` ticks over `span`.
double niceStep(double span, int count) {
    const double raw = std::max(span, 1e-9) / count,
                 p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

double niceMax(double v) {
    const double step = niceStep(std::max(v, 1e-6), 5);
    return std::ceil(std::max(v, 1e-6) / step) * step;
}

// A plot area in pixels and the data range it shows.
struct Axes {
    int x, y, w, h;
    double xmin, xmax, ymin, ymax;
    int px(double v) const { return x + int(std::lround((v - xmin) / (xmax - xmin) * w)); }
    int py(double v) const { return y + h - int(std::lround((v - ymin) / (ymax - ymin) * h)); }
};

void line(Image8& im, int x0, int y0, int x1, int y1, Rgba8 c, int thick = 1) {
    const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0), sx = x0 < x1 ? 1 : -1,
              sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        fillRect(im, x0 - thick / 2, y0 - thick / 2, thick, thick, c);
        if (x0 == x1 && y0 == y1) break;
        const int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

void hollowSquare(Image8& im, int x, int y, int r, Rgba8 c) {
    fillRect(im, x - r, y - r, 2 * r + 1, 2, c);
    fillRect(im, x - r, y + r - 1, 2 * r + 1, 2, c);
    fillRect(im, x - r, y - r, 2, 2 * r + 1, c);
    fillRect(im, x + r - 1, y - r, 2, 2 * r + 1, c);
}

// Grid, ticks with labels, axis titles and the plot's title. `xTicks`: explicit x ticks
// (a sweep's session counts) with their positions, or empty for even ones.
void drawAxes(Image8& im, const Axes& a, const std::string& title, const std::string& xLabel,
              const std::string& yLabel,
              const std::vector<std::pair<double, std::string>>& xTicks = {}) {
    const double ys = niceStep(a.ymax - a.ymin, 5);
    for (double v = std::ceil(a.ymin / ys) * ys; v <= a.ymax + 1e-9; v += ys) {
        fillRect(im, a.x, a.py(v), a.w, 1, kGrid);
        const std::string t = format(v);
        drawText(im, a.x - 8 - textWidth(t, kFont), a.py(v) - 7, t, kInk, kFont);
    }
    auto xt = xTicks;
    if (xt.empty()) {
        const double xs = niceStep(a.xmax - a.xmin, 8);
        for (double v = std::ceil(a.xmin / xs) * xs; v <= a.xmax + 1e-9; v += xs)
            xt.push_back({v, format(v)});
    }
    for (const auto& [v, t] : xt) {
        fillRect(im, a.px(v), a.y, 1, a.h, kGrid);
        fillRect(im, a.px(v), a.y + a.h, 1, 6, kInk);
        drawText(im, a.px(v) - textWidth(t, kFont) / 2, a.y + a.h + 10, t, kInk, kFont);
    }
    fillRect(im, a.x, a.y, 2, a.h + 1, kInk);
    fillRect(im, a.x, a.y + a.h, a.w + 1, 2, kInk);
    drawText(im, a.x, a.y - 50, title, kInk, kFont);
    drawText(im, a.x + a.w - textWidth(xLabel, kFont), a.y + a.h + 30, xLabel, kInk, kFont);
    drawText(im, std::max(4, a.x - 12 - textWidth(yLabel, kFont)), a.y - 28, yLabel, kInk, kFont);
}

} // namespace

void writeRunChart(const std::string& path, int width, int height, const std::string& title,
                   const std::vector<SessionResult>& sessions) {
    Image8 im = blankImage(width, height);
    std::vector<double> latency;
    double tmax = 1;
    for (const auto& s : sessions)
        for (const auto& f : s.frames) {
            if (f.kind == FrameKind::Interactive && f.latencyMs >= 0)
                latency.push_back(f.latencyMs);
            tmax = std::max(tmax, f.arrivalMs / 1000);
        }
    const client::SampleSummary sum = client::summarize(latency);
    double finalMax = 0;
    for (const auto& s : sessions)
        for (const auto& b : s.bursts)
            if (b.finalMs >= 0) finalMax = std::max(finalMax, b.finalMs - b.lastInputMs);
    // Up to the larger of p99 x 1.5 and the slowest final: outliers are drawn at the top edge.
    const double ymax = niceMax(std::max({sum.p99 * 1.5, finalMax * 1.05, 10.0}));
    drawText(im, 16, 10, title, kInk, kFont);
    const int left = 90, right = 24;
    const Axes top{left, 92,  width - left - right, int(height * 0.52) - 92, 0, niceMax(tmax),
                   0,    ymax};
    drawAxes(im, top, "interactive latency over time (points; squares: time to final)",
             "run time, s", "ms");
    for (std::size_t i = 0; i < sessions.size(); ++i) {
        const Rgba8 c = kPalette[i % 8];
        for (const auto& f : sessions[i].frames) {
            if (f.kind != FrameKind::Interactive || f.latencyMs < 0) continue;
            fillRect(im, top.px(f.arrivalMs / 1000) - 1, top.py(std::min(f.latencyMs, ymax)) - 1, 3,
                     3, c);
        }
        for (const auto& b : sessions[i].bursts)
            if (b.finalMs >= 0)
                hollowSquare(im, top.px(b.finalMs / 1000),
                             top.py(std::min(b.finalMs - b.lastInputMs, ymax)), 4, kFinal);
    }
    // The histogram: 50 bins up to 1.3 x p99 (slower frames in the last bin).
    constexpr int kBins = 50;
    const double hmax = niceMax(std::max(sum.p99 * 1.3, 1.0));
    std::vector<int> bins(kBins, 0);
    for (double l : latency)
        bins[std::size_t(std::clamp(int(l / hmax * kBins), 0, kBins - 1))] += 1;
    const int hy = int(height * 0.52) + 104;
    const double countMax = niceMax(double(*std::max_element(bins.begin(), bins.end())) + 1);
    const Axes bottom{left, hy, width - left - right, height - hy - 56, 0, hmax, 0, countMax};
    drawAxes(im, bottom,
             "interactive latency histogram (" + std::to_string(latency.size()) + " frames)",
             "latency, ms", "frames");
    for (int b = 0; b < kBins; ++b) {
        const int x0 = bottom.px(hmax * b / kBins) + 1, x1 = bottom.px(hmax * (b + 1) / kBins);
        fillRect(im, x0, bottom.py(bins[std::size_t(b)]), std::max(1, x1 - x0),
                 bottom.py(0) - bottom.py(bins[std::size_t(b)]), kPalette[0]);
    }
    int labelY = bottom.y + 6;
    for (auto [name, v] :
         {std::pair<const char*, double>{"p50", sum.p50}, {"p95", sum.p95}, {"p99", sum.p99}}) {
        const int x = bottom.px(std::min(v, hmax));
        line(im, x, bottom.y, x, bottom.y + bottom.h, kPalette[3], 2);
        const std::string t = std::string(name) + " " + format(v) + " ms";
        drawText(im, bottom.x + bottom.w - textWidth(t, kFont) - 8, labelY, t, kPalette[3], kFont);
        labelY += 20;
    }
    // A legend of the sessions' colours (the first eight).
    int lx = width - right - 16;
    for (std::size_t i = std::min<std::size_t>(sessions.size(), 8); i-- > 0;) {
        const std::string t = "#" + std::to_string(i);
        lx -= textWidth(t, kFont) + 22;
        fillRect(im, lx, 14, 12, 12, kPalette[i]);
        drawText(im, lx + 16, 12, t, kInk, kFont);
    }
    writePng(path, im.rgba.data(), width, height);
}

void writeSweepChart(const std::string& path, int width, int height, const std::string& title,
                     const std::vector<json>& runs) {
    Image8 im = blankImage(width, height);
    drawText(im, 16, 10, title, kInk, kFont);
    std::vector<double> sessions, fps, fpsMin, p50, p99;
    for (const auto& r : runs) {
        const json& o = r["overall"];
        sessions.push_back(o["sessions"].get<double>());
        fps.push_back(o["fpsInteractive"].get<double>());
        fpsMin.push_back(o["fpsInteractiveMin"].get<double>());
        p50.push_back(o["latencyMs"]["p50"].get<double>());
        p99.push_back(o["latencyMs"]["p99"].get<double>());
    }
    // Session counts evenly spaced (1, 2, 4, ... double each time).
    std::vector<std::pair<double, std::string>> ticks;
    for (std::size_t i = 0; i < sessions.size(); ++i)
        ticks.push_back({double(i), format(sessions[i])});
    const double xmax = std::max(1.0, double(sessions.size()) - 0.5);
    const int half = width / 2, top = 92, h = height - top - 70;
    const auto plot = [&](const Axes& a, const std::vector<double>& v, Rgba8 c) {
        for (std::size_t i = 0; i < v.size(); ++i) {
            if (i > 0)
                line(im, a.px(double(i - 1)), a.py(v[i - 1]), a.px(double(i)), a.py(v[i]), c, 3);
            fillRect(im, a.px(double(i)) - 4, a.py(v[i]) - 4, 9, 9, c);
        }
    };
    const double fmax = niceMax(fps.empty() ? 1 : *std::max_element(fps.begin(), fps.end()) * 1.15);
    const Axes left{90, top, half - 90 - 30, h, -0.5, xmax, 0, fmax};
    drawAxes(im, left, "interactive frames/s per session", "sessions", "fps", ticks);
    plot(left, fpsMin, kPalette[1]);
    plot(left, fps, kPalette[0]); // on top: with one session, or even sessions, they are the same
    drawText(im, left.x + left.w - 200, top + 8, "mean", kPalette[0], kFont);
    drawText(im, left.x + left.w - 200, top + 28, "slowest session", kPalette[1], kFont);
    const double lmax = niceMax(p99.empty() ? 1 : *std::max_element(p99.begin(), p99.end()) * 1.15);
    const Axes right{half + 90, top, half - 90 - 30, h, -0.5, xmax, 0, lmax};
    drawAxes(im, right, "interactive latency", "sessions", "ms", ticks);
    plot(right, p50, kPalette[2]);
    plot(right, p99, kPalette[3]);
    drawText(im, right.x + 60, top + 8, "p50", kPalette[2], kFont);
    drawText(im, right.x + 60, top + 28, "p99", kPalette[3], kFont);
    writePng(path, im.rgba.data(), width, height);
}

} // namespace svr::loadtest
