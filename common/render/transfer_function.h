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
        return TransferFunctionView{mEntries.data(), int(mEntries.size()), mLo, mScale};
    }
    // Whether any stored value in [minValue, maxValue] has non-zero opacity. O(1).
    bool anyOpaque(std::uint16_t minValue, std::uint16_t maxValue) const;
    const std::vector<TfEntry>& entries() const { return mEntries; }

private:
    std::vector<TfEntry> mEntries;
    std::vector<std::uint32_t> mOpaquePrefix; // [i] = entries with sigma > 0 among [0, i)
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
