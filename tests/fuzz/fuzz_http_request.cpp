// libFuzzer: the server's HTTP request handling on any bytes, as a connection delivers them:
// Beast's request parser with the server's limits (header, body), then HttpApi::handle, the
// code behind every /api/v1 endpoint, /healthz, /metrics and the static files, over a real
// ServerContext (CPU render worker, the datasets under SVR_FUZZ_DATA when set, the web files
// under SVR_FUZZ_WEB). Every request gets exactly one answer with a status; renders are
// bounded (64 pixels a side) so an input runs in milliseconds.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <future>
#include <memory>

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/http.hpp>

#include "net/http_api.h"
#include "net/server_context.h"
#include "render/renderer.h"

namespace {

namespace http = boost::beast::http;

svr::net::ServerContext& context() {
    static std::unique_ptr<svr::net::ServerContext> c = [] {
        svr::net::ServerOptions o;
        const char* data = std::getenv("SVR_FUZZ_DATA");
        if (data && *data) {
            o.dataDir = data;
        } else {
            o.dataDir = (std::filesystem::temp_directory_path() / "svr-fuzz-empty").string();
            std::filesystem::create_directories(o.dataDir);
        }
        if (const char* web = std::getenv("SVR_FUZZ_WEB")) o.webDir = web;
        o.maxImageSide = 64;
        o.rateLimit = 0;
        o.hostCacheBytes = 64ull << 20;
        std::vector<svr::net::WorkerRenderer> renderers;
        renderers.push_back({"cpu:0", svr::makeRenderer("cpu", 1)});
        return std::make_unique<svr::net::ServerContext>(o, std::move(renderers));
    }();
    return *c;
}

} // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static svr::net::HttpApi api(context());
    http::request_parser<http::string_body> parser;
    parser.header_limit(16 * 1024);
    parser.body_limit(context().options.maxHttpBody);
    parser.eager(true);
    boost::beast::error_code ec;
    parser.put(boost::asio::buffer(data, size), ec);
    if (ec || !parser.is_done()) return 0; // the session answers these itself (400, 431, 413)
    std::promise<unsigned> answered;
    auto status = answered.get_future();
    api.handle(parser.release(), [&answered](svr::net::Response r) {
        answered.set_value(r.result_int());
    });
    if (status.wait_for(std::chrono::seconds(30)) != std::future_status::ready) std::abort();
    const unsigned code = status.get();
    if (code < 200 || code > 599) std::abort(); // every answer has a real status
    return 0;
}
