#include "render/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace svr {

float sigmaFromOpacity(float opacity, float unitLengthMm) {
    float a = std::min(std::max(opacity, 0.f), 1.f - 1e-6f);
    return float(-std::log1p(-double(a)) / double(unitLengthMm));
}

namespace {

template <class P, class F>
auto evalCurve(const std::vector<P>& points, double x, F get) {
    if (x <= points.front().x) return get(points.front());
    if (x >= points.back().x) return get(points.back());
    auto it = std::upper_bound(points.begin(), points.end(), x,
                               [](double v, const P& p) { return v < p.x; });
    const P& b = *it;
    const P& a = *(it - 1);
    double w = b.x > a.x ? (x - a.x) / (b.x - a.x) : 0.0;
    auto va = get(a), vb = get(b);
    return va + (vb - va) * float(w);
}

struct Rgb {
    float r, g, b;
    Rgb operator+(Rgb o) const { return {r + o.r, g + o.g, b + o.b}; }
    Rgb operator-(Rgb o) const { return {r - o.r, g - o.g, b - o.b}; }
    Rgb operator*(float s) const { return {r * s, g * s, b * s}; }
};

Rgb paletteColor(std::uint32_t label) {
    const std::array<std::uint8_t, 4> c = labelPaletteColor(label);
    return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f};
}

} // namespace

RealSpan relativeSpan(const VolumeInfo& volume, std::uint16_t minStored, std::uint16_t maxStored) {
    if (volume.window.known()) return RealSpan{volume.window.lo, volume.window.hi};
    double lo = volume.mapping.toReal(minStored), hi = volume.mapping.toReal(maxStored);
    if (lo > hi) std::swap(lo, hi); // a negative slope
    return RealSpan{lo, hi};
}

TransferFunctionSpec absoluteSpec(const TransferFunctionSpec& spec, const VolumeInfo& volume,
                                  std::uint16_t minStored, std::uint16_t maxStored) {
    if (!spec.relative || volume.kind == VolumeKind::Label) return spec;
    const RealSpan span = relativeSpan(volume, minStored, maxStored);
    TransferFunctionSpec out = spec;
    out.relative = false;
    for (ColorPoint& p : out.colors) p.x = span.lo + p.x * (span.hi - span.lo);
    for (OpacityPoint& p : out.opacities) p.x = span.lo + p.x * (span.hi - span.lo);
    return out;
}

TransferFunction::TransferFunction(const TransferFunctionSpec& spec, const VolumeInfo& volume,
                                   std::uint16_t minStored, std::uint16_t maxStored) {
    double minSpacing = std::min({volume.spacing[0], volume.spacing[1], volume.spacing[2]});
    float unit = float(minSpacing);
    if (maxStored < minStored) std::swap(minStored, maxStored);

    if (volume.kind == VolumeKind::Label) {
        mLo = 0.f;
        mScale = 1.f;
        mEntries.resize(std::size_t(maxStored) + 1);
        std::vector<bool> set(mEntries.size(), false);
        auto put = [&](std::uint32_t label, Rgb c, float a) {
            if (label >= mEntries.size() || set[label]) return;
            mEntries[label] = TfEntry{c.r, c.g, c.b, sigmaFromOpacity(a, unit)};
            set[label] = true;
        };
        for (const LabelColor& l : spec.labels) put(l.value, {l.r, l.g, l.b}, l.a);
        for (const LabelInfo& l : volume.labels)
            put(l.value, {l.rgba[0] / 255.f, l.rgba[1] / 255.f, l.rgba[2] / 255.f},
                l.value == 0 ? 0.f : l.rgba[3] / 255.f * spec.labelOpacity);
        for (std::uint32_t v = 0; v < mEntries.size(); ++v)
            put(v, paletteColor(v), v == 0 ? 0.f : spec.labelOpacity);
    } else {
        std::size_t maxEntries = volume.storedBits == 8 ? 256 : 4096;
        std::size_t n = std::min<std::size_t>(maxEntries, std::size_t(maxStored - minStored) + 1);
        mLo = float(minStored);
        mScale = n > 1 ? float(double(n - 1) / double(maxStored - minStored)) : 0.f;
        const RealSpan span = relativeSpan(volume, minStored, maxStored);
        std::vector<ColorPoint> colors = spec.colors;
        std::vector<OpacityPoint> opacities = spec.opacities;
        auto byX = [](const auto& a, const auto& b) { return a.x < b.x; };
        std::stable_sort(colors.begin(), colors.end(), byX);
        std::stable_sort(opacities.begin(), opacities.end(), byX);
        if (colors.empty()) colors.push_back(ColorPoint{});
        if (opacities.empty()) {
            opacities.push_back(OpacityPoint{colors.front().x, 0.f});
            opacities.push_back(OpacityPoint{colors.back().x, 1.f});
        }
        mEntries.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            double stored = n > 1 ? double(minStored) + double(i) / double(mScale) : minStored;
            double real = volume.mapping.toReal(stored);
            double x = real;
            if (spec.relative) x = span.hi != span.lo ? (real - span.lo) / (span.hi - span.lo) : 0.0;
            Rgb c = evalCurve(colors, x, [](const ColorPoint& p) { return Rgb{p.r, p.g, p.b}; });
            float a = evalCurve(opacities, x, [](const OpacityPoint& p) { return p.a; });
            mEntries[i] = TfEntry{c.r, c.g, c.b, sigmaFromOpacity(a, unit)};
        }
    }
    mOpaquePrefix.assign(mEntries.size() + 1, 0);
    for (std::size_t i = 0; i < mEntries.size(); ++i)
        mOpaquePrefix[i + 1] = mOpaquePrefix[i] + (mEntries[i].sigma > 0.f ? 1u : 0u);
    // Running sums in double, stored as float (the core takes differences of them).
    mIntegral.assign(mEntries.size() + 1, TfEntry{});
    double r = 0, g = 0, b = 0, sigma = 0;
    for (std::size_t i = 0; i < mEntries.size(); ++i) {
        const TfEntry& e = mEntries[i];
        r += double(e.r) * e.sigma;
        g += double(e.g) * e.sigma;
        b += double(e.b) * e.sigma;
        sigma += e.sigma;
        mIntegral[i + 1] = TfEntry{float(r), float(g), float(b), float(sigma)};
    }
}

bool TransferFunction::anyOpaque(std::uint16_t minValue, std::uint16_t maxValue) const {
    if (mEntries.empty()) return false;
    TransferFunctionView v = view();
    int a = v.index(float(minValue)), b = v.index(float(maxValue));
    if (a > b) std::swap(a, b);
    return mOpaquePrefix[std::size_t(b) + 1] - mOpaquePrefix[std::size_t(a)] > 0;
}

} // namespace svr
