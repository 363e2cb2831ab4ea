#include "client/viewer/dataset_description.h"

#include <cctype>
#include <cstdio>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>

#include "core/error.h"

namespace svr::client {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;

namespace {

// Percent-encodes a path segment (dataset names are folder names: anything but '/').
std::string escapeSegment(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
            out += char(c);
        } else {
            char hex[4];
            std::snprintf(hex, sizeof hex, "%%%02X", c);
            out += hex;
        }
    }
    return out;
}

} // namespace

nlohmann::json fetchDatasetDescription(const ServerAddress& server, const std::string& dataset,
                                       const std::string& token,
                                       std::chrono::milliseconds timeout) {
    const std::string target = server.prefix + "/api/v1/datasets/" + escapeSegment(dataset);
    const std::string where = "http://" + server.hostHeader() + target;
    net::io_context ioc;
    net::ip::tcp::resolver resolver(ioc);
    beast::tcp_stream stream(ioc);
    beast::flat_buffer buffer;
    http::request<http::empty_body> request{http::verb::get, target, 11};
    request.set(http::field::host, server.hostHeader());
    request.set(http::field::user_agent, "svr-client");
    if (!token.empty()) request.set(http::field::authorization, "Bearer " + token);
    http::response_parser<http::string_body> parser;
    parser.body_limit(64u << 20);
    beast::error_code result = net::error::timed_out;
    std::string step = "resolving " + server.host;

    // One chain of handlers, the whole exchange under one deadline.
    stream.expires_after(timeout);
    resolver.async_resolve(
        server.host, std::to_string(server.port), [&](beast::error_code ec, auto results) {
            if (ec) return void(result = ec);
            step = "connecting";
            stream.async_connect(results, [&](beast::error_code ec2, const auto&) {
                if (ec2) return void(result = ec2);
                step = "sending the request";
                http::async_write(stream, request, [&](beast::error_code ec3, std::size_t) {
                    if (ec3) return void(result = ec3);
                    step = "reading the answer";
                    http::async_read(stream, buffer, parser,
                                     [&](beast::error_code ec4, std::size_t) { result = ec4; });
                });
            });
        });
    ioc.run_for(timeout + std::chrono::milliseconds(200));
    if (result) throw Error(where + ": " + step + " failed: " + result.message());

    const auto& response = parser.get();
    nlohmann::json body = nlohmann::json::parse(response.body(), nullptr, false);
    if (response.result() != http::status::ok) {
        std::string message =
            body.is_object() && body.contains("error") && body["error"].is_string()
                ? body["error"].get<std::string>()
                : std::string(response.reason());
        std::string hint;
        if (response.result() == http::status::unauthorized)
            hint = " (give the server's token with --token or SVR_TOKEN)";
        else if (response.result() == http::status::not_found)
            hint = " (GET /api/v1/datasets lists the names)";
        throw Error(where + ": " + std::to_string(response.result_int()) + " " + message + hint);
    }
    if (!body.is_object()) throw Error(where + ": the answer is not a JSON object");
    return body;
}

std::vector<std::string> presetNames(const nlohmann::json& description) {
    std::vector<std::string> names;
    if (!description.is_object() || !description.contains("presets")) return names;
    for (const auto& p : description["presets"])
        if (p.is_string()) names.push_back(p.get<std::string>());
    return names;
}

} // namespace svr::client
