// Sizes in pixels and where a frame goes in the window: as large as fits, centred, its aspect
// kept (bars left and right, or above and below). Interactive frames may be smaller than the
// viewport (resolutionScale) and are scaled up; a frame of the window's size maps 1:1.
#pragma once

#include <algorithm>
#include <cstdint>

namespace svr::client {

struct Size {
    int width = 0, height = 0;
    bool operator==(const Size& o) const { return width == o.width && height == o.height; }
    bool operator!=(const Size& o) const { return !(*this == o); }
};

struct Rect {
    int x = 0, y = 0, width = 0, height = 0;
};

inline Rect letterbox(Size frame, Size output) {
    if (frame.width <= 0 || frame.height <= 0 || output.width <= 0 || output.height <= 0) return {};
    // Integer arithmetic, so a frame of the output's size maps onto it exactly.
    Rect r;
    if (std::int64_t(frame.width) * output.height >= std::int64_t(output.width) * frame.height) {
        r.width = output.width;
        r.height = int(std::int64_t(frame.height) * output.width / frame.width);
    } else {
        r.height = output.height;
        r.width = int(std::int64_t(frame.width) * output.height / frame.height);
    }
    r.width = std::max(1, r.width);
    r.height = std::max(1, r.height);
    r.x = (output.width - r.width) / 2;
    r.y = (output.height - r.height) / 2;
    return r;
}

} // namespace svr::client
