// The stream's messages (docs/PROTOCOL.md, "Stream"): the client's JSON control messages parsed
// strictly into one struct, the session's settings with their bounds, and the server's text
// messages and binary frame header. Pure functions, no I/O: every nlohmann::json exception and
// every bad value becomes an svr::Error with a one-line message the session sends back.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/renderer.h"

namespace svr::net {

// How a session renders: interactive frames while input arrives, refinement to a final frame
// once the view has been still for stillDelayMs. Defaults as ParaViewWeb and trame users know.
struct StreamSettings {
    float tauInteractive = 8.f;   // τ of interactive frames (adapted within [tauMin, tauMax])
    float tauStill = 1.f;         // τ of the final frame
    float tauMin = 1.f, tauMax = 64.f;
    bool adaptive = true;         // adapt tauInteractive to the frame budget
    double frameBudgetMs = 33.0;  // interactive frames aim at this (30 fps)
    int qualityInteractive = 55;  // JPEG quality while moving
    int qualityStill = 92;        // JPEG quality of refinement and final frames
    bool stillPng = false;        // the final frame as lossless PNG
    int stillDelayMs = 150;       // stillness before refinement starts
    float resolutionScale = 1.f;  // interactive frames at this fraction of the viewport (0.1..1)
};

enum class MessageType { Hello, View, Settings, Dataset, Interaction };

struct ClientMessage {
    MessageType type = MessageType::View;
    std::optional<std::uint64_t> seq;    // the client's input sequence number
    std::optional<double> clientTime;    // echoed in the frames that answer it
    std::string token, dataset;          // hello, dataset
    std::optional<nlohmann::json> view;  // hello, view, dataset: a (partial) view JSON
    std::optional<nlohmann::json> settings; // hello, settings
    bool interactionEnd = false;         // interaction: "end" (refine now) or "start"
};

// Parses one text message. The shorthands {"type": "camera", "camera": {...}},
// "transferFunction", "method" and "viewport" ({"width", "height"}) become view messages.
ClientMessage parseClientMessage(const std::string& text);

// Applies a settings object (only known keys, each within its bounds) over `settings`.
StreamSettings applySettings(const nlohmann::json& j, const StreamSettings& settings);
nlohmann::json settingsToJson(const StreamSettings& s);

enum class StreamFrameKind { Interactive, Refine, Final };
const char* toString(StreamFrameKind kind);

struct FrameHeader {
    std::uint64_t seq = 0;          // frame number in this session
    std::uint64_t input = 0;        // the input sequence number this frame answers
    std::optional<double> clientTime;
    StreamFrameKind kind = StreamFrameKind::Interactive;
    bool final = false;             // the last frame for that input, at full quality
    bool complete = true;           // every brick of the cut drawn (RenderStats::final)
    std::string method;             // "split", "nearest" or "linear": the method drawn
    float tau = 0;
    int levelMin = 0, levelMax = 0; // data levels the cut drew from
    int width = 0, height = 0;      // of the image
    int viewportWidth = 0, viewportHeight = 0;
    std::string format;             // "jpeg" or "png"
    int quality = 0;
    double renderMs = 0, encodeMs = 0, queueMs = 0;
    std::int64_t bricksMissing = 0, bricksBroken = 0;
    std::int64_t bricksLoaded = 0; // bricks this frame asked the store for (not kept from before)
    std::string problem;
};

// A binary frame: 4-byte big-endian length of the header JSON, the header, the image.
std::string encodeFrame(const FrameHeader& header, const std::vector<std::uint8_t>& image);
nlohmann::json headerToJson(const FrameHeader& header);

std::string errorMessage(const std::string& message, std::optional<std::uint64_t> seq = {});

} // namespace svr::net
