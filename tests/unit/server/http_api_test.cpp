// The HTTP API of the real svr-server: health, metrics, the dataset list and metadata, the
// token, the Origin rule of the stream upgrade, the static files and the HTTP limits.
#include "server_fixture.h"

#include <algorithm>
#include <memory>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

namespace svr::test {
namespace {

using nlohmann::json;

json jsonBody(const HttpResponse& r) {
    return json::parse(r.body());
}

TEST(HttpApi, HealthzSaysOkWithBackendAndDatasets) {
    ServerProcess server;
    HttpResponse r = httpGet(server.port(), "/healthz");
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    EXPECT_EQ(r[http::field::content_type], "application/json");
    json j = jsonBody(r);
    EXPECT_EQ(j["status"], "ok");
    EXPECT_EQ(j["backend"], "cpu");
    EXPECT_EQ(j["datasets"], 2);
}

TEST(HttpApi, MetricsArePrometheusText) {
    ServerProcess server;
    ASSERT_EQ(httpGet(server.port(), "/healthz").result_int(), 200u);
    HttpResponse r = httpGet(server.port(), "/metrics");
    ASSERT_EQ(r.result_int(), 200u);
    EXPECT_EQ(r[http::field::content_type].substr(0, 25), "text/plain; version=0.0.4");
    EXPECT_NE(r.body().find("# TYPE svr_frames_total counter"), std::string::npos);
    EXPECT_NE(r.body().find("svr_stream_sessions 0"), std::string::npos);
    EXPECT_NE(r.body().find("svr_http_requests_total{code=\"200\"} 1"), std::string::npos)
        << r.body();
}

TEST(HttpApi, ListsDatasetsWithSummaries) {
    ServerProcess server;
    HttpResponse r = httpGet(server.port(), "/api/v1/datasets");
    ASSERT_EQ(r.result_int(), 200u) << r.body();
    json list = jsonBody(r)["datasets"];
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0]["name"], "ct");
    EXPECT_EQ(list[0]["dims"], json({48, 40, 32}));
    EXPECT_EQ(list[0]["kind"], "scalar");
    EXPECT_EQ(list[0]["valueRange"]["unit"], "HU");
    EXPECT_EQ(list[1]["name"], "labels");
    EXPECT_EQ(list[1]["kind"], "label");
}

TEST(HttpApi, DescribesADataset) {
    ServerProcess server;
    json ct = jsonBody(httpGet(server.port(), "/api/v1/datasets/ct"));
    EXPECT_EQ(ct["dims"], json({48, 40, 32}));
    EXPECT_EQ(ct["spacing"].size(), 3u);
    EXPECT_EQ(ct["directions"].size(), 3u);
    EXPECT_EQ(ct["histogram"]["counts"].size(), 256u);
    EXPECT_LT(ct["valueRange"]["min"].get<double>(), ct["valueRange"]["max"].get<double>());
    EXPECT_LT(ct["valueRange"]["min"].get<double>(), -500.0); // real units: air in HU
    EXPECT_EQ(ct["levels"], ct["levelInfo"].size());
    // The phantom's frame is LPS: right-handed, and the default view is the anterior one (the
    // eye on -y, superior up).
    EXPECT_EQ(ct["orientation"], "LPS");
    EXPECT_EQ(ct["mirrored"], false);
    const json& camera = ct["defaultView"]["camera"];
    EXPECT_LT(camera["position"][1].get<double>(), camera["focalPoint"][1].get<double>());
    EXPECT_EQ(camera["position"][0], camera["focalPoint"][0]);
    EXPECT_EQ(camera["viewUp"], json({0.0, 0.0, 1.0}));
    // The display window lies inside the value range.
    ASSERT_TRUE(ct.contains("window"));
    EXPECT_LT(ct["window"]["min"].get<double>(), ct["window"]["max"].get<double>());
    EXPECT_GE(ct["window"]["min"].get<double>(), ct["valueRange"]["min"].get<double>());
    EXPECT_LE(ct["window"]["max"].get<double>(), ct["valueRange"]["max"].get<double>());
    EXPECT_EQ(ct["presets"][0], "ct-bone");
    EXPECT_EQ(ct["defaultView"]["transferFunction"]["preset"], "ct-bone");
    // Each fitting preset's curves, in the units of the dataset (HU: not relative).
    ASSERT_EQ(ct["transferFunctions"].size(), ct["presets"].size());
    const json& bone = ct["transferFunctions"]["ct-bone"];
    EXPECT_FALSE(bone.contains("preset"));
    EXPECT_FALSE(bone["relative"].get<bool>());
    ASSERT_GE(bone["colors"].size(), 2u);
    EXPECT_EQ(bone["colors"].size(), bone["opacities"].size());
    EXPECT_LT(bone["opacities"][0][0].get<double>(), bone["opacities"][1][0].get<double>());

    json labels = jsonBody(httpGet(server.port(), "/api/v1/datasets/labels"));
    EXPECT_EQ(labels["kind"], "label");
    EXPECT_EQ(labels["presets"], json({"labels"}));
    EXPECT_GT(labels["transferFunctions"]["labels"]["labelOpacity"].get<double>(), 0.0);
    ASSERT_FALSE(labels["labels"].empty());
    EXPECT_TRUE(labels["labels"][0].contains("name"));
    EXPECT_EQ(labels["labels"][0]["rgba"].size(), 4u);
}

TEST(HttpApi, UnknownAndEscapingDatasetNames) {
    ServerProcess server;
    const unsigned short port = server.port();
    struct Case {
        const char* target;
        unsigned status;
    };
    for (Case c : {Case{"/api/v1/datasets/nosuch", 404}, Case{"/api/v1/datasets/..%2Fx", 400},
                   Case{"/api/v1/datasets/../x", 400}, Case{"/api/v1/datasets/..", 400},
                   Case{"/api/v1/datasets/%2e%2e", 400}, Case{"/api/v1/datasets/a%5cb", 400},
                   Case{"/api/v1/datasets/%00", 400}, Case{"/api/v1/datasets/%zz", 400},
                   Case{"/api/v1/nothing", 404}}) {
        HttpResponse r = httpGet(port, c.target);
        EXPECT_EQ(r.result_int(), c.status) << c.target << ": " << r.body();
        EXPECT_TRUE(jsonBody(r).contains("error")) << c.target;
        EXPECT_EQ(r.body().find(testDataDir()), std::string::npos) << "a server path: " << r.body();
        EXPECT_EQ(httpGet(port, "/api/v1/datasets/ct").result_int(), 200u) << "after " << c.target;
    }
}

TEST(HttpApi, ADamagedDatasetIs500AndHidesNoOther) {
    TempDir data("server-damaged");
    std::filesystem::create_directories(data.file("broken"));
    writeText(data.file("broken/bricks.db"), std::string(8192, 'x'));
    std::filesystem::copy(testDataDir() + "/labels", data.file("labels"),
                          std::filesystem::copy_options::recursive);
    ServerProcess server({"--data", data.path()});
    json list = jsonBody(httpGet(server.port(), "/api/v1/datasets"))["datasets"];
    ASSERT_EQ(list.size(), 2u);
    EXPECT_EQ(list[0]["name"], "broken");
    EXPECT_TRUE(list[0].contains("error"));
    EXPECT_EQ(list[1]["kind"], "label");
    HttpResponse r = httpGet(server.port(), "/api/v1/datasets/broken");
    EXPECT_EQ(r.result_int(), 500u) << r.body();
    EXPECT_EQ(r.body().find(data.path()), std::string::npos) << "a server path: " << r.body();
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "broken"})").result_int(),
              500u);
    EXPECT_EQ(httpPost(server.port(), "/api/v1/render", R"({"dataset": "labels", "size": [8, 8]})")
                  .result_int(),
              200u);
}

TEST(HttpApi, WrongMethodIs405) {
    ServerProcess server;
    HttpResponse r = httpPost(server.port(), "/api/v1/datasets", "{}");
    EXPECT_EQ(r.result_int(), 405u);
    EXPECT_EQ(r[http::field::allow], "GET");
    EXPECT_EQ(httpGet(server.port(), "/api/v1/render").result_int(), 405u);
}

TEST(HttpApi, KeepAliveServesManyRequestsOnOneConnection) {
    ServerProcess server;
    HttpConnection c(server.port());
    for (int i = 0; i < 5; ++i)
        EXPECT_EQ(c.exchange(makeRequest(http::verb::get, "/healthz")).result_int(), 200u);
}

TEST(HttpApi, TokenGuardsTheApiButNotHealthOrFiles) {
    ServerProcess server({"--token", "s3cret-token"});
    const unsigned short port = server.port();
    EXPECT_EQ(httpGet(port, "/api/v1/datasets").result_int(), 401u);
    EXPECT_EQ(httpGet(port, "/api/v1/datasets", "wrong").result_int(), 401u);
    EXPECT_EQ(httpGet(port, "/api/v1/datasets", "s3cret-toke").result_int(), 401u);
    EXPECT_EQ(httpGet(port, "/api/v1/datasets", "s3cret-token2").result_int(), 401u);
    EXPECT_EQ(httpPost(port, "/api/v1/render", R"({"dataset":"ct","size":[8,8]})").result_int(),
              401u);
    EXPECT_EQ(httpGet(port, "/api/v1/nothing").result_int(), 401u); // nothing learnt without it
    EXPECT_EQ(httpGet(port, "/api/v1/datasets", "s3cret-token").result_int(), 200u);
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
    EXPECT_EQ(server.log().find("s3cret"), std::string::npos) << "the token was logged";
}

TEST(HttpApi, TokenFromTheEnvironment) {
    ServerProcess server({}, {"SVR_TOKEN=from-env"});
    EXPECT_EQ(httpGet(server.port(), "/api/v1/datasets").result_int(), 401u);
    EXPECT_EQ(httpGet(server.port(), "/api/v1/datasets", "from-env").result_int(), 200u);
}

TEST(HttpApi, ForeignOriginIsRefusedBeforeTheUpgrade) {
    ServerProcess server;
    const unsigned short port = server.port();
    for (const std::string& origin :
         std::vector<std::string>{"http://evil.example", "null", "http://127.0.0.1:1",
                                  "https://127.0.0.1:1"}) {
        HttpResponse r = HttpConnection(port).raw(upgradeRequest(port, origin));
        EXPECT_EQ(r.result_int(), 403u) << origin;
    }
    // The server's own page (over TLS too, ended at a proxy), and a client that is not a
    // browser, pass the Origin check.
    for (const std::string& origin :
         std::vector<std::string>{"http://127.0.0.1:" + std::to_string(port),
                                  "https://127.0.0.1:" + std::to_string(port), ""}) {
        HttpResponse r = HttpConnection(port).raw(upgradeRequest(port, origin));
        EXPECT_NE(r.result_int(), 403u) << origin;
        EXPECT_NE(r.result_int(), 503u) << origin;
    }
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
}

TEST(HttpApi, OriginAllowlist) {
    ServerProcess server(
        {"--allow-origin", "http://a.example", "--allow-origin=http://b.example:8000/"});
    const unsigned short port = server.port();
    EXPECT_NE(HttpConnection(port).raw(upgradeRequest(port, "http://b.example:8000")).result_int(),
              403u);
    EXPECT_NE(HttpConnection(port).raw(upgradeRequest(port, "HTTP://A.example")).result_int(),
              403u);
    EXPECT_EQ(HttpConnection(port).raw(upgradeRequest(port, "http://c.example")).result_int(),
              403u);
    // With a list, the server's own host is only allowed when listed.
    EXPECT_EQ(HttpConnection(port)
                  .raw(upgradeRequest(port, "http://127.0.0.1:" + std::to_string(port)))
                  .result_int(),
              403u);
}

TEST(HttpApi, SessionCapIs503BeforeTheUpgrade) {
    ServerProcess server({"--max-sessions", "1"});
    const unsigned short port = server.port();
    HttpConnection first(port); // stays open: the one session allowed
    ASSERT_EQ(first.raw(upgradeRequest(port, "")).result_int(), 101u);
    HttpResponse second = HttpConnection(port).raw(upgradeRequest(port, ""));
    EXPECT_EQ(second.result_int(), 503u);
    EXPECT_NE(second.body().find("too many stream sessions"), std::string::npos) << second.body();
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
}

TEST(HttpApi, SessionCapHoldsForUpgradesArrivingTogether) {
    // Upgrades on several I/O threads at once: exactly the cap's worth are accepted.
    ServerProcess server({"--max-sessions", "3", "--io-threads", "4"});
    const unsigned short port = server.port();
    constexpr int kClients = 16;
    std::vector<std::unique_ptr<HttpConnection>> connections;
    for (int i = 0; i < kClients; ++i) connections.push_back(std::make_unique<HttpConnection>(port));
    std::vector<unsigned> codes(kClients, 0);
    std::vector<std::thread> threads;
    for (int i = 0; i < kClients; ++i)
        threads.emplace_back([&, i] { codes[std::size_t(i)] = connections[std::size_t(i)]->raw(upgradeRequest(port, "")).result_int(); });
    for (std::thread& t : threads) t.join();
    EXPECT_EQ(std::count(codes.begin(), codes.end(), 101u), 3);
    EXPECT_EQ(std::count(codes.begin(), codes.end(), 503u), kClients - 3);
}

TEST(HttpApi, RequestsOverTheRateLimitGet429WithRetryAfter) {
    // 2 requests per second, bursts of 4: a client sending 12 at once gets 429 for the rest.
    ServerProcess server({"--rate-limit", "2"});
    HttpConnection c(server.port());
    int ok = 0, limited = 0;
    HttpResponse last;
    for (int i = 0; i < 12; ++i) {
        HttpResponse r = c.exchange(makeRequest(http::verb::get, "/api/v1/datasets"));
        if (r.result_int() == 200) ++ok;
        if (r.result_int() == 429) {
            ++limited;
            last = r;
        }
    }
    EXPECT_GE(ok, 4);
    EXPECT_LE(ok, 6); // the burst, and what refilled while the others were answered
    EXPECT_EQ(ok + limited, 12);
    ASSERT_GT(limited, 0);
    EXPECT_EQ(last[http::field::retry_after], "1");
    EXPECT_NE(last.body().find("requests per second"), std::string::npos) << last.body();
    // The health check and metrics are not limited, and say what happened.
    EXPECT_EQ(httpGet(server.port(), "/healthz").result_int(), 200u);
    EXPECT_NE(httpGet(server.port(), "/metrics").body().find("svr_errors_total{kind=\"rate_limit\"}"),
              std::string::npos);
    std::this_thread::sleep_for(std::chrono::milliseconds(1100));
    EXPECT_EQ(c.exchange(makeRequest(http::verb::get, "/api/v1/datasets")).result_int(), 200u); // refilled
}

// Statuses of `n` dataset-list requests on one connection, each forwarded for `client`.
std::vector<unsigned> forwardedFor(HttpConnection& c, const std::string& client, int n) {
    std::vector<unsigned> codes;
    for (int i = 0; i < n; ++i) {
        HttpRequest r = makeRequest(http::verb::get, "/api/v1/datasets");
        r.set("X-Forwarded-For", client);
        codes.push_back(c.exchange(std::move(r)).result_int());
    }
    return codes;
}

TEST(HttpApi, BehindATrustedProxyTheRateLimitCountsEachForwardedClient) {
    ServerProcess proxied({"--rate-limit", "2", "--trusted-proxy", "127.0.0.1"});
    HttpConnection c(proxied.port());
    const auto a = forwardedFor(c, "10.0.0.1", 10);
    EXPECT_GT(std::count(a.begin(), a.end(), 429u), 0);
    const auto b = forwardedFor(c, "10.0.0.2", 3); // another client's own bucket
    EXPECT_EQ(std::count(b.begin(), b.end(), 200u), 3);
    // Without --trusted-proxy the header is the client's claim: one bucket for the peer.
    ServerProcess direct({"--rate-limit", "2"});
    HttpConnection d(direct.port());
    forwardedFor(d, "10.0.0.1", 10);
    const auto claimed = forwardedFor(d, "10.0.0.2", 3);
    EXPECT_GT(std::count(claimed.begin(), claimed.end(), 429u), 0);
}

TEST(HttpApi, UpgradeElsewhereIsNotFound) {
    ServerProcess server;
    std::string r = upgradeRequest(server.port(), "");
    r.replace(r.find("/api/v1/stream"), 14, "/api/v1/datasets");
    EXPECT_EQ(HttpConnection(server.port()).raw(r).result_int(), 404u);
    // And the stream without an upgrade says what it is.
    EXPECT_EQ(httpGet(server.port(), "/api/v1/stream").result_int(), 426u);
}

TEST(HttpApi, StaticFilesAreConfinedToTheWebFolder) {
    TempDir web("server-web");
    std::filesystem::create_directories(web.file("js"));
    writeText(web.file("index.html"), "<!doctype html><title>svr</title>");
    writeText(web.file("js/app.js"), "export const x = 1;");
    writeText(web.file(".hidden"), "no");
    TempDir outside("server-outside");
    writeText(outside.file("secret.txt"), "secret");
    std::filesystem::create_symlink(outside.file("secret.txt"), web.file("link.txt"));
    ServerProcess server({"--web", web.path()});
    const unsigned short port = server.port();

    HttpResponse index = httpGet(port, "/");
    ASSERT_EQ(index.result_int(), 200u);
    EXPECT_EQ(index[http::field::content_type], "text/html; charset=utf-8");
    EXPECT_EQ(index.body(), "<!doctype html><title>svr</title>");
    EXPECT_EQ(httpGet(port, "/index.html?x=1").body(), index.body());
    HttpResponse js = httpGet(port, "/js/app.js");
    ASSERT_EQ(js.result_int(), 200u);
    EXPECT_EQ(js[http::field::content_type], "text/javascript; charset=utf-8");
    EXPECT_EQ(httpGet(port, "/js/").result_int(), 404u); // no index.html there
    for (const char* target :
         {"/../", "/../server-outside/secret.txt", "/%2e%2e/secret.txt", "/js/../../secret.txt",
          "/.hidden", "/link.txt", "/missing.html", "/js\\app.js", "//etc/passwd"}) {
        HttpResponse r = httpGet(port, target);
        EXPECT_EQ(r.result_int(), 404u) << target;
        EXPECT_EQ(r.body().find("secret"), std::string::npos) << target;
    }
    EXPECT_EQ(httpPost(port, "/index.html", "{}").result_int(), 405u);
}

TEST(HttpApi, NoWebFolderMeansNotFound) {
    ServerProcess server;
    EXPECT_EQ(httpGet(server.port(), "/").result_int(), 404u);
}

TEST(HttpLimits, LongUrlIs414AndLargeHeaderIs431) {
    ServerProcess server;
    const unsigned short port = server.port();
    EXPECT_EQ(httpGet(port, "/healthz?" + std::string(9000, 'a')).result_int(), 414u);
    EXPECT_EQ(httpGet(port, "/healthz?" + std::string(40000, 'a')).result_int(), 414u);
    HttpRequest big = makeRequest(http::verb::get, "/healthz");
    big.set("X-Big", std::string(20000, 'b'));
    EXPECT_EQ(HttpConnection(port).exchange(big).result_int(), 431u);
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
}

TEST(HttpLimits, MalformedRequestIs400) {
    ServerProcess server;
    const unsigned short port = server.port();
    EXPECT_EQ(HttpConnection(port).raw("GET /healthz HTTX/1.1\r\n\r\n").result_int(), 400u);
    EXPECT_EQ(HttpConnection(port).raw("G@T /healthz HTTP/1.1\r\nHost: x\r\n\r\n").result_int(),
              400u);
    EXPECT_EQ(HttpConnection(port)
                  .raw("POST /api/v1/render HTTP/1.1\r\nHost: x\r\nContent-Length: 5\r\n"
                       "Content-Length: 7\r\n\r\n12345")
                  .result_int(),
              400u);
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
}

TEST(HttpLimits, BodyOverTheLimitIs413) {
    ServerProcess server({"--max-body", "65536"});
    const unsigned short port = server.port();
    const std::string body(65537, ' ');
    HttpConnection c(port);
    HttpResponse r = c.exchange(makeRequest(http::verb::post, "/api/v1/render", body));
    EXPECT_EQ(r.result_int(), 413u);
    EXPECT_TRUE(c.closedByServer());
    // A body at the limit is read (and then refused for what it says, not its size).
    EXPECT_EQ(httpPost(port, "/api/v1/render", std::string(65536, ' ')).result_int(), 400u);
    EXPECT_EQ(httpGet(port, "/healthz").result_int(), 200u);
}

// curl sends "Expect: 100-continue" for bodies over 1 KiB and waits for the 100 first.
TEST(HttpLimits, ExpectContinueGetsA100BeforeTheBody) {
    ServerProcess server({"--max-body", "65536"});
    const unsigned short port = server.port();
    const std::string body = R"({"dataset": "ct", "size": [8, 8]})";
    HttpConnection c(port);
    HttpResponse interim =
        c.raw("POST /api/v1/render HTTP/1.1\r\nHost: x\r\nExpect: 100-continue\r\n"
              "Content-Length: " +
              std::to_string(body.size()) + "\r\n\r\n");
    EXPECT_EQ(interim.result_int(), 100u);
    HttpResponse r = c.raw(body);
    EXPECT_EQ(r.result_int(), 200u) << r.body();
    // Over the limit: refused at once, no 100, no body read.
    HttpResponse refused = HttpConnection(port).raw(
        "POST /api/v1/render HTTP/1.1\r\nHost: x\r\nExpect: 100-continue\r\n"
        "Content-Length: 65537\r\n\r\n");
    EXPECT_EQ(refused.result_int(), 413u);
}

TEST(HttpLimits, ConnectionsOverTheCapGet503) {
    ServerProcess server({"--max-connections", "2"});
    const unsigned short port = server.port();
    auto a = std::make_unique<HttpConnection>(port);
    HttpConnection b(port);
    // Answered, so accepted and counted; both stay open (keep-alive).
    ASSERT_EQ(a->exchange(makeRequest(http::verb::get, "/healthz")).result_int(), 200u);
    ASSERT_EQ(b.exchange(makeRequest(http::verb::get, "/healthz")).result_int(), 200u);
    HttpResponse third = HttpConnection(port).raw("GET /healthz HTTP/1.1\r\nHost: x\r\n\r\n");
    EXPECT_EQ(third.result_int(), 503u);
    EXPECT_NE(third.body().find("too many connections"), std::string::npos) << third.body();
    a.reset(); // its slot comes back once the server sees it closed
    unsigned status = 0;
    for (int tries = 0; tries < 200 && status != 200u; ++tries) {
        status = httpGet(port, "/healthz").result_int();
        if (status != 200u) std::this_thread::sleep_for(10ms);
    }
    EXPECT_EQ(status, 200u);
}

TEST(HttpLimits, IdleConnectionsDoNotStopOthers) {
    ServerProcess server;
    std::vector<std::unique_ptr<HttpConnection>> idle;
    for (int i = 0; i < 8; ++i)
        idle.push_back(std::make_unique<HttpConnection>(server.port()));
    EXPECT_EQ(httpGet(server.port(), "/healthz").result_int(), 200u);
}

} // namespace
} // namespace svr::test
