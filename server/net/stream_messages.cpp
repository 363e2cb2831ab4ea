#include "net/stream_messages.h"

#include <cmath>

#include "core/error.h"

namespace svr::net {

using nlohmann::json;

namespace {

[[noreturn]] void fail(const std::string& m) {
    throw Error("message: " + m);
}

void onlyKeys(const json& j, std::initializer_list<const char*> keys) {
    for (auto it = j.begin(); it != j.end(); ++it) {
        bool known = false;
        for (const char* k : keys)
            known = known || it.key() == k;
        if (!known) fail("unknown key '" + it.key() + "'");
    }
}

double number(const json& j, const char* name, double lo, double hi) {
    if (!j.is_number()) fail(std::string(name) + " must be a number");
    const double v = j.get<double>();
    if (!std::isfinite(v) || v < lo || v > hi)
        fail(std::string(name) + " must be a finite number in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "]");
    return v;
}

std::int64_t integer(const json& j, const char* name, std::int64_t lo, std::int64_t hi) {
    // Unsigned values above INT64_MAX and floats are refused, not wrapped or truncated.
    if (j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(INT64_MAX))
        fail(std::string(name) + " is out of range");
    if (!j.is_number_integer()) fail(std::string(name) + " must be an integer");
    const std::int64_t v = j.get<std::int64_t>();
    if (v < lo || v > hi)
        fail(std::string(name) + " must be in [" + std::to_string(lo) + ", " + std::to_string(hi) +
             "]");
    return v;
}

bool boolean(const json& j, const char* name) {
    if (!j.is_boolean()) fail(std::string(name) + " must be true or false");
    return j.get<bool>();
}

std::string string(const json& j, const char* name, std::size_t maxLength) {
    if (!j.is_string()) fail(std::string(name) + " must be a string");
    std::string s = j.get<std::string>();
    if (s.size() > maxLength) fail(std::string(name) + " is too long");
    return s;
}

} // namespace

ClientMessage parseClientMessage(const std::string& text) {
    json j;
    try {
        j = json::parse(text);
    } catch (const json::exception& e) {
        fail(std::string("not valid JSON: ") + e.what());
    }
    try {
        if (!j.is_object()) fail("a message must be a JSON object");
        if (!j.contains("type")) fail("a message needs a type");
        const std::string type = string(j["type"], "type", 32);
        ClientMessage m;
        if (j.contains("seq")) m.seq = std::uint64_t(integer(j["seq"], "seq", 0, INT64_MAX));
        if (j.contains("time")) m.clientTime = number(j["time"], "time", -1e300, 1e300);
        if (type == "hello") {
            onlyKeys(j, {"type", "seq", "time", "token", "dataset", "view", "settings", "client"});
            m.type = MessageType::Hello;
            if (j.contains("token")) m.token = string(j["token"], "token", 4096);
            if (!j.contains("dataset")) fail("hello needs a dataset");
            m.dataset = string(j["dataset"], "dataset", 255);
            if (j.contains("view")) m.view = j["view"];
            if (j.contains("settings")) m.settings = j["settings"];
        } else if (type == "view") {
            onlyKeys(j, {"type", "seq", "time", "view"});
            if (!j.contains("view")) fail("a view message needs a view");
            m.view = j["view"];
        } else if (type == "camera" || type == "transferFunction" || type == "method") {
            onlyKeys(j, {"type", "seq", "time", type.c_str()});
            if (!j.contains(type)) fail("a " + type + " message needs " + type);
            m.view = json{{type, j[type]}};
        } else if (type == "viewport") {
            onlyKeys(j, {"type", "seq", "time", "width", "height"});
            if (!j.contains("width") || !j.contains("height"))
                fail("viewport needs width and height");
            m.view =
                json{{"size", json::array({integer(j["width"], "width", 1, kMaxImageSide),
                                           integer(j["height"], "height", 1, kMaxImageSide)})}};
        } else if (type == "settings") {
            onlyKeys(j, {"type", "seq", "time", "settings"});
            m.type = MessageType::Settings;
            if (!j.contains("settings")) fail("a settings message needs settings");
            m.settings = j["settings"];
        } else if (type == "dataset") {
            onlyKeys(j, {"type", "seq", "time", "dataset", "view"});
            m.type = MessageType::Dataset;
            if (!j.contains("dataset")) fail("a dataset message needs a dataset");
            m.dataset = string(j["dataset"], "dataset", 255);
            if (j.contains("view")) m.view = j["view"];
        } else if (type == "interaction") {
            onlyKeys(j, {"type", "seq", "time", "state"});
            m.type = MessageType::Interaction;
            const std::string state = j.contains("state") ? string(j["state"], "state", 8) : "";
            if (state != "start" && state != "end") fail("interaction state must be start or end");
            m.interactionEnd = state == "end";
        } else {
            fail("unknown message type '" + type + "'");
        }
        if (m.view && !m.view->is_object()) fail("view must be an object");
        if (m.settings && !m.settings->is_object()) fail("settings must be an object");
        return m;
    } catch (const json::exception& e) {
        fail(e.what());
    }
}

StreamSettings applySettings(const json& j, const StreamSettings& base) {
    StreamSettings s = base;
    try {
        onlyKeys(j, {"tauInteractive", "tauStill", "tauMin", "tauMax", "adaptive", "frameBudgetMs",
                     "qualityInteractive", "qualityStill", "stillFormat", "stillDelayMs",
                     "resolutionScale"});
        if (j.contains("tauMin")) s.tauMin = float(number(j["tauMin"], "tauMin", 0, 1e4));
        if (j.contains("tauMax")) s.tauMax = float(number(j["tauMax"], "tauMax", 0, 1e4));
        if (s.tauMin > s.tauMax) fail("tauMin must not exceed tauMax");
        if (j.contains("tauInteractive"))
            s.tauInteractive = float(number(j["tauInteractive"], "tauInteractive", 0, 1e4));
        s.tauInteractive = std::min(std::max(s.tauInteractive, s.tauMin), s.tauMax);
        if (j.contains("tauStill")) s.tauStill = float(number(j["tauStill"], "tauStill", 0, 1e4));
        if (j.contains("adaptive")) s.adaptive = boolean(j["adaptive"], "adaptive");
        if (j.contains("frameBudgetMs"))
            s.frameBudgetMs = number(j["frameBudgetMs"], "frameBudgetMs", 1, 10000);
        if (j.contains("qualityInteractive"))
            s.qualityInteractive =
                int(integer(j["qualityInteractive"], "qualityInteractive", 1, 100));
        if (j.contains("qualityStill"))
            s.qualityStill = int(integer(j["qualityStill"], "qualityStill", 1, 100));
        if (j.contains("stillFormat")) {
            const std::string f = string(j["stillFormat"], "stillFormat", 8);
            if (f != "jpeg" && f != "png") fail("stillFormat must be jpeg or png");
            s.stillPng = f == "png";
        }
        if (j.contains("stillDelayMs"))
            s.stillDelayMs = int(integer(j["stillDelayMs"], "stillDelayMs", 0, 60000));
        if (j.contains("resolutionScale"))
            s.resolutionScale = float(number(j["resolutionScale"], "resolutionScale", 0.1, 1));
        return s;
    } catch (const json::exception& e) {
        fail(e.what());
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
