#include "loadtest/http_mode.h"

#include <algorithm>
#include <cstdlib>
#include <memory>
#include <optional>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

namespace svr::loadtest {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = net::ip::tcp;
using nlohmann::json;

namespace {

constexpr std::size_t kMaxErrorsPerClient = 100;

http::request<http::string_body> makeRequest(const Options& o, http::verb verb,
                                             const std::string& path, const std::string& body) {
    http::request<http::string_body> r{verb, path, 11};
    r.set(http::field::host, o.target.hostHeader());
    r.set(http::field::user_agent, "svr-loadtest");
    if (!o.token.empty()) r.set(http::field::authorization, "Bearer " + o.token);
    if (!body.empty()) r.set(http::field::content_type, "application/json");
    r.body() = body;
    r.keep_alive(true);
    r.prepare_payload();
    return r;
}

std::chrono::milliseconds timeoutOf(const Options& o) {
    return std::chrono::milliseconds(int(o.timeoutS * 1000));
}

// An error answer's one line: the server's {"error": ...} when it sent one.
std::string errorText(const HttpReply& r) {
    const json j = json::parse(r.body, nullptr, false);
    if (j.is_object() && j.contains("error") && j["error"].is_string())
        return j["error"].get<std::string>();
    return "HTTP " + std::to_string(r.status);
}

class HttpClient : public std::enable_shared_from_this<HttpClient> {
public:
    HttpClient(net::io_context& io, const RunContext& run, const std::vector<json>& requests,
               HttpClientResult& result, std::size_t first)
        : mRun(run), mRequests(requests), mResult(result), mNext(first),
          mResolver(net::make_strand(io)), mStream(mResolver.get_executor()),
          mRetry(mResolver.get_executor()) {
        mRun.live->fetch_add(1);
    }
    ~HttpClient() { mRun.live->fetch_sub(1); }
    HttpClient(const HttpClient&) = delete;
    HttpClient& operator=(const HttpClient&) = delete;

    void start() {
        net::dispatch(mResolver.get_executor(), [self = shared_from_this()] { self->connect(); });
    }

private:
    bool over() const { return mRun.stop->load() || Clock::now() >= mRun.deadline; }

    void connect() {
        if (over()) return;
        const Target& t = mRun.options->target;
        mResolver.async_resolve(
            t.host, std::to_string(t.port),
            beast::bind_front_handler(&HttpClient::onResolve, shared_from_this()));
    }
    void onResolve(beast::error_code ec, tcp::resolver::results_type results) {
        if (ec)
            return error("connect",
                         "cannot resolve " + mRun.options->target.host + ": " + ec.message());
        mStream.expires_after(timeoutOf(*mRun.options));
        mStream.async_connect(
            results, beast::bind_front_handler(&HttpClient::onConnect, shared_from_this()));
    }
    void onConnect(beast::error_code ec, tcp::endpoint) {
        if (ec)
            return error("connect", "cannot connect to " + mRun.options->target.hostHeader() +
                                        ": " + ec.message() + " (is svr-server running there?)");
        ++mResult.connections;
        beast::error_code ignored;
        mStream.socket().set_option(tcp::no_delay(true), ignored);
        doRequest();
    }
    void doRequest() {
        if (over()) return close();
        const json& body = mRequests[mNext++ % mRequests.size()];
        mRequest = makeRequest(*mRun.options, http::verb::post, "/api/v1/render", body.dump());
        mSentMs = mRun.msSinceStart();
        mStream.expires_after(timeoutOf(*mRun.options));
        http::async_write(mStream, mRequest,
                          beast::bind_front_handler(&HttpClient::onWrite, shared_from_this()));
    }
    void onWrite(beast::error_code ec, std::size_t) {
        if (ec) return error("write", "sending the request failed: " + ec.message());
        mParser.emplace();
        mParser->body_limit(256u << 20);
        http::async_read(mStream, mBuffer, *mParser,
                         beast::bind_front_handler(&HttpClient::onRead, shared_from_this()));
    }
    void onRead(beast::error_code ec, std::size_t bytes) {
        if (ec == beast::error::timeout)
            return error("timeout", "no answer within " +
                                        std::to_string(int(mRun.options->timeoutS * 1000)) + " ms");
        if (ec) return error("read", "reading the answer failed: " + ec.message());
        auto response = mParser->release();
        HttpRecord r;
        r.sentMs = mSentMs;
        r.latencyMs = mRun.msSinceStart() - mSentMs;
        r.status = int(response.result_int());
        r.bytes = bytes;
        const auto stats = response.find("X-Svr-Stats");
        if (stats != response.end()) {
            const json j = json::parse(std::string(stats->value()), nullptr, false);
            if (j.is_object()) {
                r.renderMs = j.value("renderMs", -1.0);
                r.encodeMs = j.value("encodeMs", -1.0);
                r.queueMs = j.value("queueMs", -1.0);
            }
        }
        // 429 (the server's --rate-limit) is counted, not an error: the client waits as told.
        if (r.status != 200 && r.status != 429 && mResult.errors.size() < kMaxErrorsPerClient)
            mResult.errors.push_back(
                {r.sentMs, "status", errorText({r.status, response.body(), ""})});
        mResult.requests.push_back(r);
        int wait = 0;
        const auto retry = response.find(http::field::retry_after);
        if ((r.status == 429 || r.status == 503) && retry != response.end())
            wait = std::clamp(std::atoi(std::string(retry->value()).c_str()), 0, 60);
        const bool reconnect = !response.keep_alive();
        if (reconnect) {
            beast::error_code ignored;
            mStream.socket().shutdown(tcp::socket::shutdown_both, ignored);
            mStream.close();
        }
        if (wait == 0) return reconnect ? connect() : doRequest();
        // Never past the run's end.
        mRetry.expires_at(std::min(Clock::now() + std::chrono::seconds(wait), mRun.deadline));
        mRetry.async_wait([self = shared_from_this(), reconnect](beast::error_code e) {
            if (e) return;
            if (reconnect) return self->connect();
            self->doRequest();
        });
    }
    // Records the failure, then tries again on a new connection shortly (unless the run is
    // over or this client has failed too often).
    void error(const std::string& kind, const std::string& message) {
        mStream.close();
        if (over()) return;
        mResult.errors.push_back({mRun.msSinceStart(), kind, message});
        if (mResult.errors.size() >= kMaxErrorsPerClient) return;
        mRetry.expires_after(std::chrono::milliseconds(100));
        mRetry.async_wait([self = shared_from_this()](beast::error_code e) {
            if (!e) self->connect();
        });
    }
    void close() {
        beast::error_code ignored;
        mStream.socket().shutdown(tcp::socket::shutdown_both, ignored);
        mStream.close();
    }

    const RunContext& mRun;
    const std::vector<json>& mRequests;
    HttpClientResult& mResult;
    std::size_t mNext;
    tcp::resolver mResolver;
    beast::tcp_stream mStream;
    net::steady_timer mRetry;
    beast::flat_buffer mBuffer;
    http::request<http::string_body> mRequest;
    std::optional<http::response_parser<http::string_body>> mParser;
    double mSentMs = 0;
};

} // namespace

HttpReply httpRequest(const Options& o, const std::string& method, const std::string& path,
                      const std::string& body) {
    net::io_context io;
    tcp::resolver resolver(io);
    beast::tcp_stream stream(io);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(64u << 20);
    auto request =
        makeRequest(o, method == "POST" ? http::verb::post : http::verb::get, path, body);
    beast::error_code result = net::error::timed_out;
    std::string step = "resolve";
    stream.expires_after(timeoutOf(o));
    resolver.async_resolve(
        o.target.host, std::to_string(o.target.port),
        [&](beast::error_code ec, tcp::resolver::results_type r) {
            if (ec) return void(result = ec);
            step = "connect";
            stream.async_connect(r, [&](beast::error_code ec2, tcp::endpoint) {
                if (ec2) return void(result = ec2);
                step = "send";
                http::async_write(stream, request, [&](beast::error_code ec3, std::size_t) {
                    if (ec3) return void(result = ec3);
                    step = "read";
                    http::async_read(stream, buffer, parser,
                                     [&](beast::error_code ec4, std::size_t) { result = ec4; });
                });
            });
        });
    io.run_for(timeoutOf(o) + std::chrono::milliseconds(500));
    if (result)
        throw Error(
            method + " " + path + " on " + o.target.hostHeader() + ": " + step +
            " failed: " + result.message() +
            (step == "connect" || step == "resolve" ? " (is svr-server running there?)" : ""));
    auto response = parser.release();
    HttpReply reply;
    reply.status = int(response.result_int());
    reply.body = response.body();
    const auto stats = response.find("X-Svr-Stats");
    if (stats != response.end()) reply.stats = std::string(stats->value());
    return reply;
}

json fetchDescription(const Options& o) {
    const HttpReply r = httpRequest(o, "GET", "/api/v1/datasets/" + o.dataset);
    if (r.status != 200)
        throw Error("dataset '" + o.dataset + "': " + errorText(r) +
                    (r.status == 401   ? " (give --token or set SVR_TOKEN)"
                     : r.status == 404 ? " (see GET /api/v1/datasets)"
                                       : ""));
    json j = json::parse(r.body, nullptr, false);
    if (j.is_discarded() || !j.is_object())
        throw Error("dataset '" + o.dataset + "': the description is not JSON");
    return j;
}

std::vector<json> renderRequests(const Options& o, const client::CameraPath& path) {
    std::vector<json> out;
    json view = json::object();
    for (const auto& step : path.steps) {
        if (!step.view) continue;
        view.merge_patch(*step.view);
        json r = view;
        r["dataset"] = o.dataset;
        r["format"] = o.httpFormat;
        r["size"] = {o.width, o.height};
        out.push_back(std::move(r));
    }
    if (out.empty())
        out.push_back(
            {{"dataset", o.dataset}, {"format", o.httpFormat}, {"size", {o.width, o.height}}});
    return out;
}

void startHttpClients(net::io_context& io, const RunContext& run, const std::vector<json>& requests,
                      std::vector<HttpClientResult>& results) {
    for (std::size_t i = 0; i < results.size(); ++i) {
        results[i].index = int(i);
        // Clients start at different views, so they do not ask for the same frame at once.
        std::make_shared<HttpClient>(io, run, requests, results[i],
                                     i * requests.size() / results.size())
            ->start();
    }
}

} // namespace svr::loadtest
