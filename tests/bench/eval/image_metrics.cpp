#include "eval/image_metrics.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "core/error.h"
#include "eval/colour.h"

namespace svr::eval {

namespace {

std::vector<double> luminance(const std::uint8_t* rgba, std::int64_t pixels) {
    std::vector<double> y(static_cast<std::size_t>(pixels));
    for (std::int64_t i = 0; i < pixels; ++i)
        y[std::size_t(i)] = 0.299 * rgba[4 * i] + 0.587 * rgba[4 * i + 1] + 0.114 * rgba[4 * i + 2];
    return y;
}

// Separable Gaussian filter, "valid" output: (width - 10) x (height - 10).
std::vector<double> blurValid(const std::vector<double>& in, int width, int height,
                              const std::array<double, 11>& k) {
    const int ow = width - 10, oh = height - 10;
    std::vector<double> rows(std::size_t(ow) * std::size_t(height));
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0.0;
            for (int i = 0; i < 11; ++i) s += k[std::size_t(i)] * in[std::size_t(y) * width + x + i];
            rows[std::size_t(y) * ow + x] = s;
        }
    std::vector<double> out(std::size_t(ow) * std::size_t(oh));
    for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
            double s = 0.0;
            for (int i = 0; i < 11; ++i) s += k[std::size_t(i)] * rows[std::size_t(y + i) * ow + x];
            out[std::size_t(y) * ow + x] = s;
        }
    return out;
}

std::array<double, 256> srgbTable() {
    std::array<double, 256> t{};
    for (int i = 0; i < 256; ++i) t[std::size_t(i)] = double(i) / 255.0;
    return t;
}

} // namespace

double psnr(const std::uint8_t* test, const std::uint8_t* ref, int width, int height) {
    const std::int64_t pixels = std::int64_t(width) * height;
    double sum = 0.0;
    for (std::int64_t i = 0; i < pixels; ++i)
        for (int c = 0; c < 3; ++c) {
            double d = double(test[4 * i + c]) - double(ref[4 * i + c]);
            sum += d * d;
        }
    if (pixels <= 0 || sum == 0.0) return kMaxPsnr;
    double mse = sum / double(3 * pixels);
    return std::min(kMaxPsnr, 10.0 * std::log10(255.0 * 255.0 / mse));
}

double ssim(const std::uint8_t* test, const std::uint8_t* ref, int width, int height) {
    if (width < 11 || height < 11)
        throw Error("ssim: images must be at least 11x11 (got " + std::to_string(width) + "x" +
                    std::to_string(height) + ")");
    std::array<double, 11> k{};
    double sum = 0.0;
    for (int i = 0; i < 11; ++i) {
        k[std::size_t(i)] = std::exp(-double((i - 5) * (i - 5)) / (2.0 * 1.5 * 1.5));
        sum += k[std::size_t(i)];
    }
    for (double& v : k) v /= sum;
    const std::int64_t pixels = std::int64_t(width) * height;
    std::vector<double> x = luminance(test, pixels), y = luminance(ref, pixels);
    std::vector<double> xx(x.size()), yy(x.size()), xy(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
        xx[i] = x[i] * x[i];
        yy[i] = y[i] * y[i];
        xy[i] = x[i] * y[i];
    }
    std::vector<double> mx = blurValid(x, width, height, k), my = blurValid(y, width, height, k);
    std::vector<double> sxx = blurValid(xx, width, height, k), syy = blurValid(yy, width, height, k),
                        sxy = blurValid(xy, width, height, k);
    const double c1 = (0.01 * 255.0) * (0.01 * 255.0), c2 = (0.03 * 255.0) * (0.03 * 255.0);
    double total = 0.0;
    for (std::size_t i = 0; i < mx.size(); ++i) {
        double vx = sxx[i] - mx[i] * mx[i], vy = syy[i] - my[i] * my[i];
        double cov = sxy[i] - mx[i] * my[i];
        total += ((2.0 * mx[i] * my[i] + c1) * (2.0 * cov + c2)) /
                 ((mx[i] * mx[i] + my[i] * my[i] + c1) * (vx + vy + c2));
    }
    return total / double(mx.size());
}

double meanCiede2000(const std::uint8_t* test, const std::uint8_t* ref, const float* testF,
                     const float* refF, int width, int height, std::int64_t* footprint) {
    static const std::array<double, 256> unit = srgbTable();
    const std::int64_t pixels = std::int64_t(width) * height;
    const float minAlpha = 1.f / 255.f;
    double sum = 0.0;
    std::int64_t count = 0;
    for (std::int64_t i = 0; i < pixels; ++i) {
        if (!(testF[4 * i + 3] >= minAlpha || refF[4 * i + 3] >= minAlpha)) continue;
        const std::uint8_t* a = test + 4 * i;
        const std::uint8_t* b = ref + 4 * i;
        ++count;
        if (a[0] == b[0] && a[1] == b[1] && a[2] == b[2]) continue;
        sum += ciede2000(srgbToLab(unit[a[0]], unit[a[1]], unit[a[2]]),
                         srgbToLab(unit[b[0]], unit[b[1]], unit[b[2]]));
    }
    if (footprint) *footprint = count;
    return count > 0 ? sum / double(count) : 0.0;
}

double silhouetteError(const float* testF, const float* refF, int width, int height,
                       float threshold) {
    const std::int64_t pixels = std::int64_t(width) * height;
    std::int64_t diff = 0, refCount = 0;
    for (std::int64_t i = 0; i < pixels; ++i) {
        bool a = testF[4 * i + 3] > threshold, b = refF[4 * i + 3] > threshold;
        diff += a != b;
        refCount += b;
    }
    return double(diff) / double(std::max<std::int64_t>(1, refCount));
}

} // namespace svr::eval
