#include "eval/false_colour.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "eval/colour.h"

namespace svr::eval {

namespace {

struct Point {
    double x, y; // chromaticity (r, g) / (r + g + b)
    Rgb ray;     // colour / (r + g + b)
};

double cross(const Point& o, const Point& a, const Point& b) {
    return (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
}

double dot3(const Rgb& a, const Rgb& b) {
    return double(a[0]) * b[0] + double(a[1]) * b[1] + double(a[2]) * b[2];
}

double dist2(const Rgb& a, const Rgb& b) {
    double s = 0.0;
    for (int c = 0; c < 3; ++c) s += (double(a[std::size_t(c)]) - b[std::size_t(c)]) *
                                     (double(a[std::size_t(c)]) - b[std::size_t(c)]);
    return s;
}

Point chromaticity(const Rgb& p) {
    double s = double(p[0]) + p[1] + p[2];
    return Point{p[0] / s, p[1] / s, Rgb{float(p[0] / s), float(p[1] / s), float(p[2] / s)}};
}

} // namespace

ColourCone::ColourCone(const std::vector<Rgb>& colours, bool withWhite) {
    std::vector<Point> pts;
    for (const Rgb& c : colours) {
        if (!(c[0] >= 0.f && c[1] >= 0.f && c[2] >= 0.f))
            throw Error("ColourCone: colours must be finite and non-negative");
        if (double(c[0]) + c[1] + c[2] > 1e-9) pts.push_back(chromaticity(c));
    }
    if (withWhite) pts.push_back(chromaticity(Rgb{1.f, 1.f, 1.f}));
    std::sort(pts.begin(), pts.end(),
              [](const Point& a, const Point& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
    pts.erase(std::unique(pts.begin(), pts.end(),
                          [](const Point& a, const Point& b) {
                              return std::fabs(a.x - b.x) < 1e-9 && std::fabs(a.y - b.y) < 1e-9;
                          }),
              pts.end());
    if (pts.size() < 3) {
        for (const Point& p : pts) mRays.push_back(p.ray);
        return;
    }
    // Andrew's monotone chain, counter-clockwise, collinear points dropped.
    std::vector<Point> hull(2 * pts.size());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
        while (k >= 2 && cross(hull[k - 2], hull[k - 1], pts[i]) <= 1e-12) --k;
        hull[k++] = pts[i];
    }
    for (std::size_t i = pts.size() - 1, t = k + 1; i > 0; --i) {
        while (k >= t && cross(hull[k - 2], hull[k - 1], pts[i - 1]) <= 1e-12) --k;
        hull[k++] = pts[i - 1];
    }
    hull.resize(k - 1);
    for (const Point& p : hull) mRays.push_back(p.ray);
}

bool ColourCone::contains(const Rgb& p, float tolerance) const {
    return dist2(nearest(p), p) <= double(tolerance) * tolerance;
}

Rgb ColourCone::nearest(const Rgb& p) const {
    const double s = double(p[0]) + p[1] + p[2];
    if (mRays.empty() || !(s > 0.0)) return Rgb{0.f, 0.f, 0.f};
    if (mRays.size() >= 3) { // inside the polygon of chromaticities: p itself
        Point q = chromaticity(p);
        bool inside = true;
        for (std::size_t i = 0; i < mRays.size() && inside; ++i) {
            const Rgb& a = mRays[i];
            const Rgb& b = mRays[(i + 1) % mRays.size()];
            Point pa{a[0], a[1], a}, pb{b[0], b[1], b};
            inside = cross(pa, pb, q) >= -1e-9;
        }
        if (inside) return p;
    }
    // Outside: the nearest point lies on an extreme ray or a face between neighbouring rays.
    Rgb best{0.f, 0.f, 0.f};
    double bestD = dist2(best, p);
    auto consider = [&](const Rgb& c) {
        double d = dist2(c, p);
        if (d < bestD) {
            bestD = d;
            best = c;
        }
    };
    for (const Rgb& g : mRays) {
        double t = std::max(0.0, dot3(p, g) / dot3(g, g));
        consider(Rgb{float(t * g[0]), float(t * g[1]), float(t * g[2])});
    }
    const std::size_t faces = mRays.size() == 2 ? 1 : (mRays.size() >= 3 ? mRays.size() : 0);
    for (std::size_t i = 0; i < faces; ++i) {
        const Rgb& a = mRays[i];
        const Rgb& b = mRays[(i + 1) % mRays.size()];
        double aa = dot3(a, a), bb = dot3(b, b), ab = dot3(a, b), pa = dot3(p, a), pb = dot3(p, b);
        double det = aa * bb - ab * ab;
        if (!(std::fabs(det) > 1e-15)) continue;
        double u = (pa * bb - pb * ab) / det, v = (pb * aa - pa * ab) / det;
        if (u >= 0.0 && v >= 0.0)
            consider(Rgb{float(u * a[0] + v * b[0]), float(u * a[1] + v * b[1]),
                         float(u * a[2] + v * b[2])});
    }
    return best;
}

FalseColourResult falseColour(const float* testF, int width, int height,
                              const std::vector<std::int32_t>& coneOfPixel,
                              const std::vector<ColourCone>& cones,
                              const FalseColourOptions& options) {
    const std::int64_t pixels = std::int64_t(width) * height;
    if (std::int64_t(coneOfPixel.size()) != pixels)
        throw Error("falseColour: one cone index per pixel is needed");
    const ColourCone whiteOnly;
    FalseColourResult r;
    for (std::int64_t i = 0; i < pixels; ++i) {
        const float* px = testF + 4 * i;
        const float alpha = px[3];
        if (!(alpha >= options.minAlpha)) continue;
        ++r.pixels;
        std::int32_t ci = coneOfPixel[std::size_t(i)];
        const ColourCone& cone = ci >= 0 && std::size_t(ci) < cones.size() ? cones[std::size_t(ci)]
                                                                           : whiteOnly;
        Rgb p{px[0], px[1], px[2]};
        Rgb q = cone.nearest(p);
        if (dist2(p, q) < 1e-12) continue;
        auto straight = [alpha](float v) { return std::clamp(double(v) / alpha, 0.0, 1.0); };
        double d = ciede2000(srgbToLab(straight(p[0]), straight(p[1]), straight(p[2])),
                             srgbToLab(straight(q[0]), straight(q[1]), straight(q[2])));
        if (d > options.deltaE) ++r.falsePixels;
    }
    r.fraction = double(r.falsePixels) / double(std::max<std::int64_t>(1, r.pixels));
    return r;
}

} // namespace svr::eval
