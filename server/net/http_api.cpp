#include "net/http_api.h"

#include <chrono>

#include "core/error.h"
#include "net/dataset_json.h"
#include "net/security.h"
#include "render/json_checks.h"
#include "render/view_json.h"
#include "store/brick_store.h"

namespace svr::net {

using nlohmann::json;

namespace {

// An answer other than 200, thrown inside a handler and turned into a JSON error.
struct HttpFailure {
    http::status status;
    std::string message;
};

constexpr std::string_view kApi = "/api/";
constexpr std::string_view kDatasets = "/api/v1/datasets";
constexpr std::chrono::seconds kRenderDeadline{60}; // then the frame is cancelled: 503

bool startsWith(std::string_view s, std::string_view prefix) {
    return s.substr(0, prefix.size()) == prefix;
}

// What the registry would refuse as a name (it says why); the rest are merely unknown (404).
bool plainName(const std::string& name) {
    return !name.empty() && name.size() <= 255 && name != "." && name != ".." &&
           name.find_first_of(std::string("/\\\0", 3)) == std::string::npos;
}

// The registry's messages name the data folder; a client learns no server paths from them.
std::string withoutPaths(std::string message, const std::string& root) {
    if (message.rfind(root + ": ", 0) == 0) message.erase(0, root.size() + 2);
    for (std::size_t at; !root.empty() && (at = message.find(root)) != std::string::npos;)
        message.replace(at, root.size(), "the data folder");
    return message;
}

// The kind under which /metrics counts an error answer (svr_errors_total{kind=...}).
const char* errorKind(http::status status) {
    switch (status) {
    case http::status::bad_request:
        return "bad_request";
    case http::status::not_found:
        return "not_found";
    case http::status::method_not_allowed:
        return "method";
    case http::status::upgrade_required:
        return "not_upgraded";
    case http::status::service_unavailable:
        return "busy";
    default:
        return "internal";
    }
}

Response withHeaders(Response res, const Request& request) {
    res.set(http::field::server, "svr-server");
    res.set(http::field::cache_control, "no-store");
    res.keep_alive(request.keep_alive());
    res.prepare_payload();
    return res;
}

Response methodNotAllowed(const Request& request, const char* allow) {
    Response res =
        jsonError(request, http::status::method_not_allowed, std::string("use ") + allow + " here");
    res.set(http::field::allow, allow);
    return res;
}

// The request's own keys; the rest of the object is the view (docs/PROTOCOL.md).
struct RenderRequest {
    std::string dataset;
    ImageFormat format = ImageFormat::Png; // final quality by default: lossless
    int quality = 95;
};

RenderRequest renderRequest(const json& j) {
    RenderRequest r;
    if (!j.is_object())
        throw HttpFailure{http::status::bad_request, "request: expected a JSON object"};
    auto dataset = j.find("dataset");
    if (dataset == j.end() || !dataset->is_string() || dataset->get<std::string>().empty())
        throw HttpFailure{http::status::bad_request,
                          "request: \"dataset\" (a dataset name) is required"};
    r.dataset = dataset->get<std::string>();
    if (auto f = j.find("format"); f != j.end()) {
        const std::string format = f->is_string() ? f->get<std::string>() : "";
        if (format == "png")
            r.format = ImageFormat::Png;
        else if (format == "jpeg" || format == "jpg")
            r.format = ImageFormat::Jpeg;
        else
            throw HttpFailure{http::status::bad_request,
                              "request: \"format\" must be \"png\" or \"jpeg\""};
    }
    if (auto q = j.find("quality"); q != j.end()) {
        try {
            r.quality = int(json_checks::integer(*q, "request", "\"quality\"", 1, 100));
        } catch (const Error& e) {
            throw HttpFailure{http::status::bad_request, e.what()};
        }
    }
    return r;
}

} // namespace

std::string errorJson(const std::string& message) {
    return json{{"error", message}}.dump();
}

Response jsonResponse(const Request& request, http::status status, const json& body) {
    Response res{status, request.version()};
    res.set(http::field::content_type, "application/json");
    // Replace bad UTF-8 (a name from a file) rather than throw while answering.
    res.body() = body.dump(-1, ' ', false, json::error_handler_t::replace);
    return withHeaders(std::move(res), request);
}

Response jsonError(const Request& request, http::status status, const std::string& message) {
    return jsonResponse(request, status, json{{"error", message}});
}

HttpApi::HttpApi(ServerContext& context) : mContext(context), mStatic(context.options.webDir) {}

void HttpApi::stop() {
    mStopping = true;
}

void HttpApi::cancelRenders() {
    std::lock_guard<std::mutex> lock(mRenderMutex);
    for (const auto& token : mRenders)
        token->cancel();
}

void HttpApi::handle(Request&& request, Reply reply) {
    const std::string_view target = request.target();
    const std::string_view rawPath = target.substr(0, target.find('?'));
    const http::verb method = request.method();
    try {
        if (mStopping)
            throw HttpFailure{http::status::service_unavailable, "the server is shutting down"};
        const auto decoded = decodeUrlPath(rawPath);
        if (!decoded || decoded->empty() || (*decoded)[0] != '/')
            throw HttpFailure{http::status::bad_request, "malformed URL path"};
        const std::string& path = *decoded;
        if (startsWith(path, kApi)) {
            if (!bearerTokenMatches(request[http::field::authorization], mContext.options.token)) {
                mContext.metrics.error("auth");
                Response res = jsonError(request, http::status::unauthorized,
                                         "a valid token is required: Authorization: Bearer TOKEN");
                res.set(http::field::www_authenticate, "Bearer");
                return reply(std::move(res));
            }
            if (path == kDatasets) {
                if (method != http::verb::get) return reply(methodNotAllowed(request, "GET"));
                return listDatasets(request, reply);
            }
            if (startsWith(path, std::string(kDatasets) + "/")) {
                if (method != http::verb::get) return reply(methodNotAllowed(request, "GET"));
                return describeDataset(request, path.substr(kDatasets.size() + 1), reply);
            }
            if (path == "/api/v1/render") {
                if (method != http::verb::post) return reply(methodNotAllowed(request, "POST"));
                return render(request, reply);
            }
            if (path == "/api/v1/stream")
                throw HttpFailure{http::status::upgrade_required, "/api/v1/stream is a WebSocket"};
            throw HttpFailure{http::status::not_found, "no such endpoint"};
        }
        if (path == "/healthz") {
            if (method != http::verb::get) return reply(methodNotAllowed(request, "GET"));
            return reply(jsonResponse(request, http::status::ok,
                                      {{"status", "ok"},
                                       {"backend", mContext.workers.backend()},
                                       {"server", mContext.name},
                                       {"workers", mContext.workers.size()},
                                       {"datasets", mContext.registry.names().size()}}));
        }
        if (path == "/metrics") {
            if (method != http::verb::get) return reply(methodNotAllowed(request, "GET"));
            Response res{http::status::ok, request.version()};
            res.set(http::field::content_type, "text/plain; version=0.0.4; charset=utf-8");
            res.body() = mContext.metrics.prometheusText(mContext);
            return reply(withHeaders(std::move(res), request));
        }
        if (method != http::verb::get && method != http::verb::head)
            return reply(methodNotAllowed(request, "GET, HEAD"));
        return reply(mStatic.serve(request, path));
    } catch (const HttpFailure& f) {
        mContext.metrics.error(errorKind(f.status));
        reply(jsonError(request, f.status, f.message));
    } catch (const std::exception& e) {
        // Nothing a client sends may take the server down: anything unforeseen is a 500.
        mContext.metrics.error("internal");
        reply(jsonError(request, http::status::internal_server_error, e.what()));
    }
}

std::shared_ptr<Dataset> HttpApi::openDataset(const std::string& name) const {
    const auto names = mContext.registry.names();
    const bool known = std::find(names.begin(), names.end(), name) != names.end();
    try {
        return mContext.registry.open(name);
    } catch (const StoreError& e) {
        const std::string message = withoutPaths(e.what(), mContext.registry.rootDir());
        if (known) throw HttpFailure{http::status::internal_server_error, message};
        throw HttpFailure{plainName(name) ? http::status::not_found : http::status::bad_request,
                          message};
    }
}

void HttpApi::listDatasets(const Request& request, const Reply& reply) {
    json list = json::array();
    for (const std::string& name : mContext.registry.names()) {
        try {
            list.push_back(datasetSummary(name, *mContext.registry.open(name)->store));
        } catch (const std::exception& e) { // one damaged dataset does not hide the others
            list.push_back(
                {{"name", name}, {"error", withoutPaths(e.what(), mContext.registry.rootDir())}});
        }
    }
    reply(jsonResponse(request, http::status::ok, {{"datasets", list}}));
}

void HttpApi::describeDataset(const Request& request, const std::string& name, const Reply& reply) {
    std::shared_ptr<Dataset> dataset = openDataset(name);
    reply(jsonResponse(request, http::status::ok, datasetDescription(name, *dataset->store)));
}

void HttpApi::render(const Request& request, const Reply& reply) {
    json body;
    try {
        body = json::parse(request.body());
    } catch (const json::exception& e) {
        throw HttpFailure{http::status::bad_request,
                          std::string("request: malformed JSON: ") + e.what()};
    }
    const RenderRequest r = renderRequest(body);
    FrameJob job;
    job.dataset = openDataset(r.dataset);
    try {
        job.view = parseView(body, defaultView(job.dataset->store->volume()), "request",
                             {"dataset", "format", "quality"});
    } catch (const std::exception& e) { // svr::Error, and any json::exception it let through
        throw HttpFailure{http::status::bad_request, e.what()};
    }
    const int maxSide = mContext.options.maxImageSide;
    if (job.view.width > maxSide || job.view.height > maxSide)
        throw HttpFailure{http::status::bad_request, "request: \"size\" must be at most " +
                                                         std::to_string(maxSide) + " per side"};
    job.format = r.format;
    job.quality = r.quality;
    job.options.waitForBricks = true; // a final frame
    job.cancel = std::make_shared<CancelToken>();
    job.cancel->setDeadline(CancelToken::Clock::now() + kRenderDeadline);
    auto cancel = job.cancel;
    {
        std::lock_guard<std::mutex> lock(mRenderMutex);
        mRenders.insert(cancel);
    }
    auto forget = [this, cancel] {
        std::lock_guard<std::mutex> lock(mRenderMutex);
        mRenders.erase(cancel);
    };
    // The request itself is not needed any more: only what the response copies from it.
    Request head{request.method(), request.target(), request.version()};
    head.keep_alive(request.keep_alive());
    auto done = [this, head, reply, forget](std::exception_ptr error, EncodedFrame frame) {
        forget();
        try {
            if (error) std::rethrow_exception(error);
        } catch (const Error& e) {
            mContext.metrics.error("bad_request");
            return reply(jsonError(head, http::status::bad_request, e.what()));
        } catch (const std::exception& e) {
            mContext.metrics.error("render");
            return reply(jsonError(head, http::status::internal_server_error,
                                   std::string("render failed: ") + e.what()));
        }
        if (frame.stats.cancelled || frame.bytes.empty())
            return reply(jsonError(head, http::status::service_unavailable,
                                   "render cancelled (shutdown or the " +
                                       std::to_string(kRenderDeadline.count()) + " s deadline)"));
        mContext.metrics.frame(FrameKind::Http, frame.renderMs, frame.encodeMs, frame.queueMs,
                               frame.bytes.size(), frame.stats.bricksLoaded,
                               frame.stats.bytesResident);
        json stats = json::parse(statsToJson(frame.stats));
        stats["queueMs"] = frame.queueMs;
        stats["renderMs"] = frame.renderMs;
        stats["encodeMs"] = frame.encodeMs;
        Response res{http::status::ok, head.version()};
        res.set(http::field::content_type, mimeType(frame.format));
        res.set("X-Svr-Stats", stats.dump(-1, ' ', true, json::error_handler_t::replace));
        res.body().assign(reinterpret_cast<const char*>(frame.bytes.data()), frame.bytes.size());
        reply(withHeaders(std::move(res), head));
    };
    if (!mContext.workers.forRequest().service.submit(std::move(job), std::move(done))) {
        forget();
        throw HttpFailure{http::status::service_unavailable,
                          "the render queue is full; retry later"};
    }
}

} // namespace svr::net
