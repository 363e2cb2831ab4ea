#include "net/stream_messages.h"

#include <cmath>

#include "core/error.h"
#include "render/json_checks.h"

namespace svr::net {

using nlohmann::json;

namespace {

using namespace json_checks;

const std::string kWhat = "message"; // every error reads "message: ..."

} // namespace

ClientMessage parseClientMessage(const std::string& text) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        fail(kWhat, std::string("not valid JSON: ") + e.what());
    }
    try {
        if (!j.is_object()) fail(kWhat, "a message must be a JSON object");
        if (!j.contains("type")) fail(kWhat, "a message needs a type");
        const std::string type = string(j["type"], kWhat, "type", 32);
        ClientMessage m;
        if (j.contains("seq")) m.seq = std::uint64_t(integer(j["seq"], kWhat, "seq", 0, INT64_MAX));
        if (j.contains("time")) m.clientTime = number(j["time"], kWhat, "time");
        if (type == "hello") {
            onlyKeys(j, kWhat, "the message",
                     {"type", "seq", "time", "token", "dataset", "view", "settings", "client"});
            m.type = MessageType::Hello;
            if (j.contains("token")) m.token = string(j["token"], kWhat, "token", 4096);
            if (!j.contains("dataset")) fail(kWhat, "hello needs a dataset");
            m.dataset = string(j["dataset"], kWhat, "dataset", 255);
            if (j.contains("view")) m.view = j["view"];
            if (j.contains("settings")) m.settings = j["settings"];
        } else if (type == "view") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", "view"});
            if (!j.contains("view")) fail(kWhat, "a view message needs a view");
            m.view = j["view"];
        } else if (type == "camera" || type == "transferFunction" || type == "method") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", type.c_str()});
            if (!j.contains(type)) fail(kWhat, "a " + type + " message needs " + type);
            m.view = json{{type, j[type]}};
        } else if (type == "viewport") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", "width", "height"});
            if (!j.contains("width") || !j.contains("height"))
                fail(kWhat, "viewport needs width and height");
            m.view = json{
                {"size", json::array({integer(j["width"], kWhat, "width", 1, kMaxImageSide),
                                      integer(j["height"], kWhat, "height", 1, kMaxImageSide)})}};
        } else if (type == "settings") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", "settings"});
            m.type = MessageType::Settings;
            if (!j.contains("settings")) fail(kWhat, "a settings message needs settings");
            m.settings = j["settings"];
        } else if (type == "dataset") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", "dataset", "view"});
            m.type = MessageType::Dataset;
            if (!j.contains("dataset")) fail(kWhat, "a dataset message needs a dataset");
            m.dataset = string(j["dataset"], kWhat, "dataset", 255);
            if (j.contains("view")) m.view = j["view"];
        } else if (type == "interaction") {
            onlyKeys(j, kWhat, "the message", {"type", "seq", "time", "state"});
            m.type = MessageType::Interaction;
            const std::string state =
                j.contains("state") ? string(j["state"], kWhat, "state", 8) : "";
            if (state != "start" && state != "end")
                fail(kWhat, "interaction state must be start or end");
            m.interactionEnd = state == "end";
        } else {
            fail(kWhat, "unknown message type '" + type + "'");
        }
        if (m.view && !m.view->is_object()) fail(kWhat, "view must be an object");
        if (m.settings && !m.settings->is_object()) fail(kWhat, "settings must be an object");
        return m;
    } catch (const json::exception& e) {
        fail(kWhat, e.what());
    }
}

StreamSettings applySettings(const json& j, const StreamSettings& base) {
    StreamSettings s = base;
    try {
        onlyKeys(j, kWhat, "settings",
                 {"tauInteractive", "tauStill", "tauMin", "tauMax", "adaptive", "frameBudgetMs",
                  "qualityInteractive", "qualityStill", "stillFormat", "stillDelayMs",
                  "resolutionScale"});
        if (j.contains("tauMin")) s.tauMin = float(number(j["tauMin"], kWhat, "tauMin", 0, 1e4));
        if (j.contains("tauMax")) s.tauMax = float(number(j["tauMax"], kWhat, "tauMax", 0, 1e4));
        if (s.tauMin > s.tauMax) fail(kWhat, "tauMin must not exceed tauMax");
        if (j.contains("tauInteractive"))
            s.tauInteractive = float(number(j["tauInteractive"], kWhat, "tauInteractive", 0, 1e4));
        s.tauInteractive = std::min(std::max(s.tauInteractive, s.tauMin), s.tauMax);
        if (j.contains("tauStill"))
            s.tauStill = float(number(j["tauStill"], kWhat, "tauStill", 0, 1e4));
        if (j.contains("adaptive")) s.adaptive = boolean(j["adaptive"], kWhat, "adaptive");
        if (j.contains("frameBudgetMs"))
            s.frameBudgetMs = number(j["frameBudgetMs"], kWhat, "frameBudgetMs", 1, 10000);
        if (j.contains("qualityInteractive"))
            s.qualityInteractive =
                int(integer(j["qualityInteractive"], kWhat, "qualityInteractive", 1, 100));
        if (j.contains("qualityStill"))
            s.qualityStill = int(integer(j["qualityStill"], kWhat, "qualityStill", 1, 100));
        if (j.contains("stillFormat")) {
            const std::string f = string(j["stillFormat"], kWhat, "stillFormat", 8);
            if (f != "jpeg" && f != "png") fail(kWhat, "stillFormat must be jpeg or png");
            s.stillPng = f == "png";
        }
        if (j.contains("stillDelayMs"))
            s.stillDelayMs = int(integer(j["stillDelayMs"], kWhat, "stillDelayMs", 0, 60000));
        if (j.contains("resolutionScale"))
            s.resolutionScale =
                float(number(j["resolutionScale"], kWhat, "resolutionScale", 0.1, 1));
        return s;
    } catch (const json::exception& e) {
        fail(kWhat, e.what());
    }
}

json settingsToJson(const StreamSettings& s) {
    return json{{"tauInteractive", s.tauInteractive},
                {"tauStill", s.tauStill},
                {"tauMin", s.tauMin},
                {"tauMax", s.tauMax},
                {"adaptive", s.adaptive},
                {"frameBudgetMs", s.frameBudgetMs},
                {"qualityInteractive", s.qualityInteractive},
                {"qualityStill", s.qualityStill},
                {"stillFormat", s.stillPng ? "png" : "jpeg"},
                {"stillDelayMs", s.stillDelayMs},
                {"resolutionScale", s.resolutionScale}};
}

const char* toString(StreamFrameKind kind) {
    switch (kind) {
    case StreamFrameKind::Interactive:
        return "interactive";
    case StreamFrameKind::Refine:
        return "refine";
    case StreamFrameKind::Final:
        return "final";
    }
    return "?";
}

json headerToJson(const FrameHeader& h) {
    json j{{"type", "frame"},
           {"seq", h.seq},
           {"input", h.input},
           {"kind", toString(h.kind)},
           {"final", h.final},
           {"complete", h.complete},
           {"method", h.method},
           {"tau", h.tau},
           {"levels", json::array({h.levelMin, h.levelMax})},
           {"width", h.width},
           {"height", h.height},
           {"viewport", json::array({h.viewportWidth, h.viewportHeight})},
           {"format", h.format},
           {"quality", h.quality},
           {"renderMs", h.renderMs},
           {"encodeMs", h.encodeMs},
           {"queueMs", h.queueMs},
           {"bricksMissing", h.bricksMissing},
           {"bricksBroken", h.bricksBroken},
           {"bricksLoaded", h.bricksLoaded}};
    if (h.clientTime) j["clientTime"] = *h.clientTime;
    if (!h.problem.empty()) j["problem"] = h.problem;
    return j;
}

std::string encodeFrame(const FrameHeader& header, const std::vector<std::uint8_t>& image) {
    const std::string h = headerToJson(header).dump(-1, ' ', false, json::error_handler_t::replace);
    std::string out;
    out.reserve(4 + h.size() + image.size());
    const std::uint32_t n = std::uint32_t(h.size());
    out.push_back(char(n >> 24));
    out.push_back(char(n >> 16));
    out.push_back(char(n >> 8));
    out.push_back(char(n));
    out += h;
    out.append(reinterpret_cast<const char*>(image.data()), image.size());
    return out;
}

std::string errorMessage(const std::string& message, std::optional<std::uint64_t> seq) {
    json j{{"type", "error"}, {"message", message}};
    if (seq) j["seq"] = *seq;
    // Parser messages quote the input, which may not be UTF-8.
    return j.dump(-1, ' ', false, json::error_handler_t::replace);
}

} // namespace svr::net
