#include "loadtest/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include "client/core/latency_stats.h"
#include "core/error.h"

namespace svr::loadtest {

using client::summarize;
using client::toJson;
using nlohmann::json;

namespace {

constexpr std::size_t kErrorsListed = 20;

double perSecond(double count, double ms) {
    return ms > 0 ? count * 1000.0 / ms : 0.0;
}

json errorsJson(const std::vector<ErrorRecord>& errors) {
    json byKind = json::object(), first = json::array();
    for (const auto& e : errors) {
        byKind[e.kind] = byKind.value(e.kind, 0) + 1;
        if (first.size() < kErrorsListed)
            first.push_back({{"timeMs", e.timeMs}, {"kind", e.kind}, {"message", e.message}});
    }
    return {{"count", errors.size()}, {"byKind", byKind}, {"first", first}};
}

// The samples of one or more sessions that a summary is made of.
struct Samples {
    std::vector<double> latency, toFinal, render, encode, queue, rest, decode, finalRender,
        finalEncode, tau;
    std::vector<double> refinePasses,
        refineMs;                     // per burst with a final: passes and their server time
    std::vector<double> inputLatency; // every input: until a frame shows it or a newer one
    double framesByKind[3] = {0, 0, 0};
    double burstFrames = 0, burstMs = 0; // interactive frames during bursts, bursts' length
    double frames = 0, activeMs = 0, bytes = 0;
    double inputs = 0, answered = 0, dropped = 0, finalsMissing = 0, bursts = 0, notices = 0;

    void add(const SessionResult& s) {
        std::vector<double> passes(s.bursts.size(), 0), passMs(s.bursts.size(), 0);
        for (const auto& f : s.frames) {
            framesByKind[int(f.kind)] += 1;
            if (f.kind != FrameKind::Interactive && f.burst >= 0 &&
                s.bursts[std::size_t(f.burst)].lastSeq == f.input) {
                passes[std::size_t(f.burst)] += 1;
                passMs[std::size_t(f.burst)] += f.queueMs + f.renderMs + f.encodeMs;
            }
            if (f.decodeMs >= 0) decode.push_back(f.decodeMs);
            if (f.kind == FrameKind::Final) {
                finalRender.push_back(f.renderMs);
                finalEncode.push_back(f.encodeMs);
            }
            if (f.kind != FrameKind::Interactive || f.latencyMs < 0) continue;
            latency.push_back(f.latencyMs);
            tau.push_back(f.tau);
            render.push_back(f.renderMs);
            encode.push_back(f.encodeMs);
            queue.push_back(f.queueMs);
            rest.push_back(std::max(0.0, f.latencyMs - f.renderMs - f.encodeMs - f.queueMs));
            if (f.burst >= 0) {
                const BurstRecord& b = s.bursts[std::size_t(f.burst)];
                if (f.arrivalMs <= b.lastInputMs && b.lastInputMs > b.startMs) burstFrames += 1;
            }
        }
        for (std::size_t i = 0; i < s.bursts.size(); ++i) {
            const BurstRecord& b = s.bursts[i];
            if (b.inputs == 0) continue;
            bursts += 1;
            burstMs += b.lastInputMs - b.startMs;
            if (b.finalMs >= 0) {
                toFinal.push_back(b.finalMs - b.lastInputMs);
                refinePasses.push_back(passes[i]);
                refineMs.push_back(passMs[i]);
            } else {
                finalsMissing += 1;
            }
        }
        // Frames come in arrival order; the newest input shown so far only grows.
        std::uint64_t shown = 0;
        std::size_t next = 1;
        for (const auto& f : s.frames) {
            shown = std::max(shown, f.input);
            for (; next <= shown && next < s.inputSentMs.size(); ++next)
                inputLatency.push_back(f.arrivalMs - s.inputSentMs[next]);
        }
        frames += double(s.frames.size());
        if (s.replayStartMs >= 0) activeMs += std::max(0.0, s.endMs - s.replayStartMs);
        bytes += double(s.bytesReceived);
        inputs += double(s.inputsSent);
        answered += double(s.inputsAnswered);
        dropped += double(s.framesDropped);
        notices += double(s.notices);
    }

    json figures() const {
        const auto med = [](const std::vector<double>& v) { return client::percentile(v, 50); };
        const auto count = [](double v) { return std::uint64_t(std::llround(v)); };
        return {
            {"frames",
             {{"interactive", count(framesByKind[0])},
              {"refine", count(framesByKind[1])},
              {"final", count(framesByKind[2])},
              {"total", count(frames)}}},
            {"fpsInteractive", perSecond(burstFrames, burstMs)},
            {"fps", perSecond(frames, activeMs)},
            {"latencyMs", toJson(summarize(latency))},
            {"inputLatencyMs", toJson(summarize(inputLatency))},
            {"timeToFinalMs", toJson(summarize(toFinal))},
            {"bursts", count(bursts)},
            {"finalsMissing", count(finalsMissing)},
            {"bytesPerSecond", perSecond(bytes, activeMs)},
            {"inputsSent", count(inputs)},
            {"inputsSuperseded", count(inputs - answered)},
            {"framesDropped", count(dropped)},
            {"notices", count(notices)},
            {"server",
             {{"renderMsP50", med(render)},
              {"encodeMsP50", med(encode)},
              {"queueMsP50", med(queue)},
              {"tauInteractiveP50", med(tau)},
              {"finalRenderMsP50", med(finalRender)},
              {"finalEncodeMsP50", med(finalEncode)},
              {"refinePassesP50", med(refinePasses)},
              {"refineServerMsP50", med(refineMs)}}},
            {"client", {{"restMsP50", med(rest)}, {"decodeMs", toJson(summarize(decode))}}},
        };
    }
};

// Each burst, with the frames that answer its last input (interactive in flight, refinement
// passes, final): where its time to final went.
json burstsJson(const SessionResult& s) {
    json out = json::array();
    for (std::size_t i = 0; i < s.bursts.size(); ++i) {
        const BurstRecord& b = s.bursts[i];
        if (b.inputs == 0) continue;
        json passes = json::array();
        for (const auto& f : s.frames)
            if (f.burst == int(i) && f.input == b.lastSeq)
                passes.push_back({{"kind", toString(f.kind)},
                                  {"tau", f.tau},
                                  {"arrivalMs", f.arrivalMs - b.lastInputMs},
                                  {"queueMs", f.queueMs},
                                  {"renderMs", f.renderMs},
                                  {"encodeMs", f.encodeMs}});
        out.push_back(
            {{"startMs", b.startMs},
             {"lastInputMs", b.lastInputMs},
             {"inputs", b.inputs},
             {"timeToFinalMs", b.finalMs >= 0 ? json(b.finalMs - b.lastInputMs) : json(nullptr)},
             {"lastInputFrames", passes}});
    }
    return out;
}

} // namespace

json streamReport(const Options& o, const json& config, const std::vector<SessionResult>& sessions,
                  double runMs) {
    json perSession = json::array();
    Samples all;
    std::vector<ErrorRecord> errors;
    std::vector<double> fpsInteractive;
    std::vector<double> pictureBack;    // lost -> the first final frame after the reconnect
    std::vector<double> firstFrameBack; // lost -> the first frame after it
    int completed = 0, reconnectCount = 0;
    for (const auto& s : sessions) {
        Samples one;
        one.add(s);
        all.add(s);
        json j = one.figures();
        j["index"] = s.index;
        j["sessionId"] = s.sessionId;
        j["servers"] = s.servers;
        json reconnects = json::array();
        for (const ReconnectRecord& r : s.reconnects) {
            reconnects.push_back({{"lostMs", r.lostMs},
                                  {"reason", r.reason},
                                  {"server", r.server},
                                  {"attempts", r.attempts},
                                  {"lastFailure", r.lastFailure},
                                  {"readyMs", r.readyMs >= 0 ? json(r.readyMs - r.lostMs) : json(nullptr)},
                                  {"firstFrameMs", r.frameMs >= 0 ? json(r.frameMs - r.lostMs) : json(nullptr)},
                                  {"finalMs", r.finalMs >= 0 ? json(r.finalMs - r.lostMs) : json(nullptr)}});
            ++reconnectCount;
            if (r.frameMs >= 0) firstFrameBack.push_back(r.frameMs - r.lostMs);
            if (r.finalMs >= 0) pictureBack.push_back(r.finalMs - r.lostMs);
        }
        j["reconnects"] = reconnects;
        j["serverSession"] = s.serverSession;
        j["warmupMs"] = s.warmupMs;
        j["replayStartMs"] = s.replayStartMs;
        j["endMs"] = s.endMs;
        j["completed"] = s.completed;
        j["errors"] = errorsJson(s.errors);
        j["burstList"] = burstsJson(s);
        completed += s.completed;
        fpsInteractive.push_back(j["fpsInteractive"].get<double>());
        errors.insert(errors.end(), s.errors.begin(), s.errors.end());
        perSession.push_back(std::move(j));
    }
    json overall = all.figures();
    // Frame rates are per session (what one user sees); the aggregate is the server's output.
    overall["fpsInteractive"] = fpsInteractive.empty() ? 0.0 : [&] {
        double sum = 0;
        for (double f : fpsInteractive)
            sum += f;
        return sum / double(fpsInteractive.size());
    }();
    overall["fpsInteractiveMin"] =
        fpsInteractive.empty() ? 0.0
                               : *std::min_element(fpsInteractive.begin(), fpsInteractive.end());
    // The server's output: the sessions' rates added up.
    double fpsSum = 0, bytesSum = 0;
    for (const auto& s : perSession) {
        fpsSum += s["fps"].get<double>();
        bytesSum += s["bytesPerSecond"].get<double>();
    }
    overall["fpsAggregate"] = fpsSum;
    overall["bytesPerSecond"] = bytesSum;
    overall["sessions"] = sessions.size();
    overall["sessionsCompleted"] = completed;
    overall["errors"] = errorsJson(errors);
    overall["reconnects"] = reconnectCount;
    overall["reconnectFirstFrameMs"] = toJson(summarize(firstFrameBack));
    overall["reconnectFinalMs"] = toJson(summarize(pictureBack));
    std::map<std::string, int> perServer; // sessions by the server of their first ready
    for (const auto& s : sessions)
        if (!s.servers.empty()) ++perServer[s.servers.front()];
    overall["sessionsPerServer"] = perServer;
    const json& l = overall["latencyMs"];
    const json& srv = overall["server"];
    json profile{
        {"latencyMsP50", l["p50"]},
        {"inputLatencyMsP50", overall["inputLatencyMs"]["p50"]},
        {"inputLatencyMsP95", overall["inputLatencyMs"]["p95"]},
        {"queueMsP50", srv["queueMsP50"]},
        {"renderMsP50", srv["renderMsP50"]},
        {"encodeMsP50", srv["encodeMsP50"]},
        {"restMsP50", overall["client"]["restMsP50"]},
        {"decodeMsP50", overall["client"]["decodeMs"]["p50"]},
        {"tauInteractiveP50", srv["tauInteractiveP50"]},
        {"timeToFinalMsP50", overall["timeToFinalMs"]["p50"]},
        {"refinePassesP50", srv["refinePassesP50"]},
        {"refineServerMsP50", srv["refineServerMsP50"]},
        {"finalRenderMsP50", srv["finalRenderMsP50"]},
        {"note",
         "medians of interactive frames; rest = latency - queue - render - encode: the wait for "
         "the "
         "frame in flight (newest wins), the server's write queue, the network and the client"},
    };
    (void)o;
    return {{"tool", "svr-loadtest"}, {"mode", "stream"},   {"config", config},
            {"runMs", runMs},         {"overall", overall}, {"profile", profile},
            {"sessions", perSession}};
}

json httpReport(const Options& o, const json& config, const std::vector<HttpClientResult>& clients,
                double runMs) {
    (void)o;
    std::vector<double> latency, render, encode, queue;
    std::map<std::string, int> statuses;
    double bytes = 0, ok = 0;
    std::vector<ErrorRecord> errors;
    json perClient = json::array();
    for (const auto& c : clients) {
        std::vector<double> mine;
        for (const auto& r : c.requests) {
            statuses[std::to_string(r.status)] += 1;
            bytes += double(r.bytes);
            if (r.status != 200) continue;
            ok += 1;
            latency.push_back(r.latencyMs);
            mine.push_back(r.latencyMs);
            if (r.renderMs >= 0) render.push_back(r.renderMs);
            if (r.encodeMs >= 0) encode.push_back(r.encodeMs);
            if (r.queueMs >= 0) queue.push_back(r.queueMs);
        }
        errors.insert(errors.end(), c.errors.begin(), c.errors.end());
        perClient.push_back({{"index", c.index},
                             {"requests", c.requests.size()},
                             {"connections", c.connections},
                             {"requestsPerSecond", perSecond(double(c.requests.size()), runMs)},
                             {"latencyMs", toJson(summarize(mine))},
                             {"errors", errorsJson(c.errors)}});
    }
    double total = 0;
    for (const auto& c : clients)
        total += double(c.requests.size());
    json overall{{"clients", clients.size()},
                 {"requests", std::uint64_t(total)},
                 {"requestsOk", std::uint64_t(ok)},
                 {"requestsPerSecond", perSecond(total, runMs)},
                 {"latencyMs", toJson(summarize(latency))},
                 {"statusCounts", statuses},
                 {"rateLimited", statuses.count("429") ? statuses["429"] : 0},
                 {"bytesPerSecond", perSecond(bytes, runMs)},
                 {"server",
                  {{"renderMsP50", client::percentile(render, 50)},
                   {"encodeMsP50", client::percentile(encode, 50)},
                   {"queueMsP50", client::percentile(queue, 50)}}},
                 {"errors", errorsJson(errors)}};
    if (overall["rateLimited"].get<int>() > 0)
        overall["note"] =
            "the server answered 429 (its --rate-limit): each client waited Retry-After; "
            "start svr-server with --rate-limit 0 to measure renders, not the limit";
    return {{"tool", "svr-loadtest"}, {"mode", "http"},     {"config", config},
            {"runMs", runMs},         {"overall", overall}, {"clients", perClient}};
}

void writeJson(const std::string& path, const json& j) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
        if (!f) throw fileError(path, "cannot write the report: " + errnoText());
        f << j.dump(2) << "\n";
        if (!f) throw fileError(path, "cannot write the report: " + errnoText());
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw fileError(path, "cannot write the report: " + ec.message());
}

} // namespace svr::loadtest
