// The status line: rates over the last second, latency from the echoed clientTime, the frame's
// level, tau, method and state.
#include <gtest/gtest.h>

#include "client/viewer/status_line.h"
#include "image/text.h"

namespace svr::client {
namespace {

TEST(StatusLine, SaysFpsLatencyLevelTauAndFinal) {
    StatusLine s;
    s.setConnection("open");
    s.setVolume({{"dims", {48, 40, 32}}, {"spacing", {1, 1, 2}}});
    nlohmann::json header{{"kind", "interactive"}, {"final", false},
                          {"levels", {1, 2}},      {"tau", 8},
                          {"method", "split"},     {"clientTime", 1000.0}};
    s.bytes(51200, 1000);
    s.frameShown(header, 1040);
    s.frameShown(header, 1060);
    std::string text = s.text(1100);
    EXPECT_EQ(text, "2 fps | 60 ms latency | levels 1-2 | tau 8 | split | interactive | 50 kB/s | "
                    "48x40x32 voxels");
    header["kind"] = "final";
    header["final"] = true;
    header["levels"] = {0, 0};
    header["tau"] = 1.5;
    header["clientTime"] = 1900.0;
    s.frameShown(header, 2050);
    text = s.text(2100); // the first frames and the bytes are more than a second old
    EXPECT_EQ(
        text,
        "1 fps | 150 ms latency | level 0 | tau 1.5 | split | FINAL | 0 kB/s | 48x40x32 voxels");
    s.setConnection("retrying in 1.0 s");
    EXPECT_NE(s.text(2100).find("retrying in 1.0 s"), std::string::npos);
    EXPECT_EQ(frameState({{"kind", "refine"}, {"final", false}}), "refining");
}

TEST(StatusLine, RendersABarOfTheWindowsWidth) {
    StatusLine s;
    const Image8 bar = s.render(300, 2, 0);
    EXPECT_EQ(bar.width, 300);
    EXPECT_EQ(bar.height, StatusLine::barHeight(2));
    EXPECT_EQ(StatusLine::barHeight(1), kGlyphLineHeight + 6);
    int text = 0;
    for (std::size_t i = 0; i < bar.rgba.size(); i += 4)
        text += bar.rgba[i] == 255;
    EXPECT_GT(text, 50) << "the text is drawn";
    EXPECT_EQ(bar.rgba[3], 170) << "the bar is translucent";
}

} // namespace
} // namespace svr::client
