// Transfer functions: the user's description (points in real units, ParaView-style separate
// colour and opacity curves, per-label colours) and the table the core samples, with the
// range test that drives empty-space skipping.
//
// Opacity unit. An opacity a given by the user is the opacity of a slab ONE LEVEL-0 VOXEL
// thick, measured along the SMALLEST spacing (u = min(spacing) mm), so it means the same thing
// for isotropic and anisotropic data and at every level of detail. The table stores the
// extinction coefficient sigma = -ln(1 - a) / u per mm, and a constant segment of length dt mm
// contributes alpha = 1 - exp(-sigma dt) exactly (a = 1 is capped at 1 - 1e-6).
//
// Table. Scalar volumes: N entries (256 for 8-bit data, 4096 for 16-bit, fewer when the data's
// stored range is narrower) spanning the dataset's stored range [lo, hi] (level 0's
// min/max); entry i holds the TF at stored value lo + i / scale, scale = (N - 1) / (hi - lo),
// and a value v reads entry round((v - lo) * scale). Label volumes: one entry per label value
// 0..hi, read exactly. Lookup is monotone, so the entries a brick can reach are exactly those
// between the entries of its min and max: anyOpaque(min, max) is a prefix-count query, rebuilt
// with the table on every TF change and never touching brick data.
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hostdev.h"
#include "volume/volume_info.h"

namespace svr {

struct TfEntry {
    float r = 0.f, g = 0.f, b = 0.f; // emission colour, 0..1
    float sigma = 0.f;               // extinction per mm
};

// What the core sees: plain pointer + size, valid on host or device alike.
struct TransferFunctionView {
    const TfEntry* entries = nullptr;
    int count = 0;
    float lo = 0.f;
    float scale = 0.f;
    // count + 1 running sums of (r sigma, g sigma, b sigma, sigma) over the entries: [k] sums
    // entries 0..k-1 (TransferFunction::view() always sets it; null only in a view made by hand,
    // which then cannot pre-integrate).
    const TfEntry* integral = nullptr;

    // The integral of (c sigma, sigma) over table position x (entry k spans [k - 1/2, k + 1/2);
    // past the ends the end entries go on), from the running sums.
    SVR_HOSTDEV TfEntry integralTo(float x) const {
        const float top = float(count) - 0.5f;
        const float xc = x < -0.5f ? -0.5f : (x > top ? top : x);
        int k = int(xc + 0.5f);
        k = k > count - 1 ? count - 1 : k;
        const TfEntry& e = entries[k];
        const TfEntry& p = integral[k];
        const float w = xc - (float(k) - 0.5f) + (x - xc); // the rest of x beyond an end too
        return TfEntry{p.r + w * e.r * e.sigma, p.g + w * e.g * e.sigma, p.b + w * e.b * e.sigma,
                       p.sigma + w * e.sigma};
    }

    // Whether some value strictly between the entries of `va` and `vb` has extinction, the
    // entries of va and vb being transparent (from the running sums: equal where every entry
    // between is 0, exactly, as sums of zeros are). False without the running sums.
    SVR_HOSTDEV bool visibleBetween(float va, float vb) const {
        if (!integral) return false;
        float xa = (va - lo) * scale, xb = (vb - lo) * scale;
        if (xa > xb) {
            const float t = xa;
            xa = xb;
            xb = t;
        }
        return integralTo(xb).sigma > integralTo(xa).sigma;
    }

    // The transfer function averaged over the values a linear segment passes from `va` to
    // `vb` (stored units), the values held at `low` and `high` where it would leave that range
    // (the time it would spend past an end is spent at that end): the mean extinction, and the
    // extinction-weighted mean colour.
    SVR_HOSTDEV TfEntry average(float va, float vb, float low, float high) const {
        if (va > vb) {
            const float t = va;
            va = vb;
            vb = t;
        }
        const float span = vb - va;
        if (!(span > 0.f)) return lookup(va < low ? low : (va > high ? high : va));
        const float below = low > va ? (low - va) / span : 0.f;
        const float above = vb > high ? (vb - high) / span : 0.f;
        const float inside = 1.f - below - above;
        float r = 0.f, g = 0.f, b = 0.f, sigma = 0.f;
        auto add = [&](const TfEntry& e, float w) {
            r += w * e.r * e.sigma;
            g += w * e.g * e.sigma;
            b += w * e.b * e.sigma;
            sigma += w * e.sigma;
        };
        if (below > 0.f) add(lookup(low), below < 1.f ? below : 1.f);
        if (above > 0.f) add(lookup(high), above < 1.f ? above : 1.f);
        if (inside > 0.f) {
            const float a = va > low ? va : low, c = vb < high ? vb : high;
            const float xa = (a - lo) * scale, xc = (c - lo) * scale;
            const int ka = index(a), kc = index(c);
            if (!(xc - xa > 0.f)) {
                add(lookup(0.5f * (a + c)), inside);
            } else if (kc - ka <= 2) {
                // A few entries: their overlaps summed directly (the running sums' rounding
                // would show over so short a stretch).
                const float w = inside / (xc - xa);
                for (int k = ka; k <= kc; ++k) {
                    const float from = xa > float(k) - 0.5f ? xa : float(k) - 0.5f;
                    const float to = xc < float(k) + 0.5f ? xc : float(k) + 0.5f;
                    if (to > from) add(entries[k], w * (to - from));
                }
            } else {
                const TfEntry ia = integralTo(xa), ic = integralTo(xc);
                const float w = inside / (xc - xa);
                r += w * (ic.r - ia.r);
                g += w * (ic.g - ia.g);
                b += w * (ic.b - ia.b);
                sigma += w * (ic.sigma - ia.sigma);
            }
        }
        if (!(sigma > 0.f)) return TfEntry{};
        const float inv = 1.f / sigma;
        return TfEntry{r * inv, g * inv, b * inv, sigma};
    }

    SVR_HOSTDEV int index(float value) const {
        // floor(x) clamped to [0, count - 1], the floor a truncation once x >= 1.
        const float x = (value - lo) * scale + 0.5f;
        if (!(x >= 1.f)) return 0; // also NaN
        if (x >= float(count - 1)) return count - 1;
        return int(x);
    }
    SVR_HOSTDEV const TfEntry& lookup(float value) const { return entries[index(value)]; }
};

struct ColorPoint {
    double x = 0.0;
    float r = 1.f, g = 1.f, b = 1.f;
};
struct OpacityPoint {
    double x = 0.0;
    float a = 0.f;
};
struct LabelColor {
    std::uint32_t value = 0;
    float r = 1.f, g = 1.f, b = 1.f, a = 1.f;
};

constexpr std::size_t kMaxTfPoints = 4096;
constexpr std::size_t kMaxLabelColors = 65536;

// The user's transfer function. x is in real units (HU for CT; volume_info.h ValueMapping) or,
// with `relative`, a fraction 0..1 of the dataset's display window (relativeSpan: the
// foreground's values, volume/value_window.h; the whole value range when unknown). Curves are piecewise
// linear, clamped at their ends. Empty opacity curve: a ramp from 0 to 1 across the colour
// points. Label volumes use `labels`, then the volume's own label colours, then a fixed
// palette with `labelOpacity`; label 0 is transparent unless listed.
struct TransferFunctionSpec {
    std::string preset; // name when it came from a preset, "" otherwise
    bool relative = false;
    std::vector<ColorPoint> colors;
    std::vector<OpacityPoint> opacities;
    std::vector<LabelColor> labels;
    float labelOpacity = 0.5f;
};

class TransferFunction {
public:
    TransferFunction() = default;
    // minStored/maxStored: the dataset's stored value range (cut.h storedValueRange).
    TransferFunction(const TransferFunctionSpec& spec, const VolumeInfo& volume,
                     std::uint16_t minStored, std::uint16_t maxStored);

    TransferFunctionView view() const {
        return TransferFunctionView{mEntries.data(), int(mEntries.size()), mLo, mScale, mIntegral.data()};
    }
    // Whether any stored value in [minValue, maxValue] has non-zero opacity. O(1).
    bool anyOpaque(std::uint16_t minValue, std::uint16_t maxValue) const;
    // Whether anyOpaque answers every question as `other`'s does (the same visible values).
    bool sameOpacity(const TransferFunction& other) const {
        return mLo == other.mLo && mScale == other.mScale && mOpaquePrefix == other.mOpaquePrefix;
    }
    const std::vector<TfEntry>& entries() const { return mEntries; }
    const std::vector<TfEntry>& integral() const { return mIntegral; } // entries() + 1 sums

private:
    std::vector<TfEntry> mEntries;
    std::vector<std::uint32_t> mOpaquePrefix; // [i] = entries with sigma > 0 among [0, i)
    std::vector<TfEntry> mIntegral;            // TransferFunctionView::integral
    float mLo = 0.f, mScale = 0.f;
};

// What x in [0, 1] of a relative transfer function spans, in real units: the volume's display
// window (value_window.h) when known, else its whole value range (the stored range given).
struct RealSpan {
    double lo = 0.0, hi = 0.0;
};
RealSpan relativeSpan(const VolumeInfo& volume, std::uint16_t minStored, std::uint16_t maxStored);

// The same curves in real units (relative off), for a viewer that draws them over the data's
// values; specs that are not relative, and label volumes, come back as they are.
TransferFunctionSpec absoluteSpec(const TransferFunctionSpec& spec, const VolumeInfo& volume,
                                  std::uint16_t minStored, std::uint16_t maxStored);

// sigma per mm for an opacity per unit length (see the header comment).
float sigmaFromOpacity(float opacity, float unitLengthMm);

} // namespace svr
