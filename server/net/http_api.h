// The HTTP API (docs/PROTOCOL.md, "HTTP API"): /api/v1/datasets, /api/v1/datasets/{name},
// POST /api/v1/render, /healthz, /metrics and the web viewer's static files. Every error is a
// JSON body {"error": "..."} with its status. Renders run on the render service's workers,
// never on the I/O thread that read the request.
#pragma once

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <string>

#include <boost/beast/http/message.hpp>
#include <boost/beast/http/status.hpp>
#include <boost/beast/http/string_body.hpp>
#include <nlohmann/json.hpp>

#include "net/server_context.h"
#include "net/static_files.h"

namespace svr::net {

namespace http = boost::beast::http;
using Request = http::request<http::string_body>;
using Response = http::response<http::string_body>;

// {"error": message} as text (for a WebSocket error message too).
std::string errorJson(const std::string& message);
// A response to `request` (its HTTP version and keep-alive) with a JSON body.
Response jsonResponse(const Request& request, http::status status, const nlohmann::json& body);
// A JSON error response: {"error": message}.
Response jsonError(const Request& request, http::status status, const std::string& message);

class HttpApi {
public:
    // Called once per request with its answer; on the calling thread, or on a render worker for
    // a render (the session posts it back to its own executor).
    using Reply = std::function<void(Response)>;

    explicit HttpApi(ServerContext& context);

    // Answers one request that is not a WebSocket upgrade.
    void handle(Request&& request, Reply reply);

    // Shutdown: stop() answers new requests with 503 (renders in flight go on);
    // cancelRenders() then ends the renders still running once the grace period is over.
    void stop();
    bool stopping() const { return mStopping.load(); }
    void cancelRenders();

    // Requests read and not yet answered on the wire (kept by the HTTP sessions), so that
    // shutdown can let them finish.
    std::atomic<int> answering{0};
    // HTTP connections open now (kept by the HTTP sessions), against --max-connections.
    std::atomic<int> connections{0};

private:
    void listDatasets(const Request& request, const Reply& reply);
    void describeDataset(const Request& request, const std::string& name, const Reply& reply);
    void render(const Request& request, const Reply& reply);
    std::shared_ptr<Dataset> openDataset(const std::string& name) const; // throws HttpFailure

    ServerContext& mContext;
    StaticFiles mStatic;
    std::atomic<bool> mStopping{false};
    std::mutex mRenderMutex;
    std::set<std::shared_ptr<CancelToken>> mRenders; // in flight, cancelled on stop
};

} // namespace svr::net
