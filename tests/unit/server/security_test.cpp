// The token and Origin checks (server/net/security.h) and the URL-path decoding the API and the
// static files rely on, as plain functions.
#include <gtest/gtest.h>

#include "core/error.h"
#include "net/security.h"
#include "net/server_options.h"
#include "net/static_files.h"

namespace svr::net {
namespace {

TEST(Security, ConstantTimeEqualsIsEquality) {
    EXPECT_TRUE(constantTimeEquals("", ""));
    EXPECT_TRUE(constantTimeEquals("abc", "abc"));
    EXPECT_FALSE(constantTimeEquals("abc", "abd"));
    EXPECT_FALSE(constantTimeEquals("abc", "ab"));
    EXPECT_FALSE(constantTimeEquals("ab", "abc"));
    EXPECT_FALSE(constantTimeEquals(std::string("a\0b", 3), std::string("a\0c", 3)));
}

TEST(Security, BearerToken) {
    EXPECT_TRUE(bearerTokenMatches("", ""));         // no token configured
    EXPECT_TRUE(bearerTokenMatches("anything", "")); // likewise
    EXPECT_TRUE(bearerTokenMatches("Bearer t0k", "t0k"));
    EXPECT_TRUE(bearerTokenMatches("bearer t0k", "t0k"));  // the scheme has no case
    EXPECT_FALSE(bearerTokenMatches("Bearer T0K", "t0k")); // the token has
    EXPECT_FALSE(bearerTokenMatches("", "t0k"));
    EXPECT_FALSE(bearerTokenMatches("t0k", "t0k"));
    EXPECT_FALSE(bearerTokenMatches("Basic t0k", "t0k"));
    EXPECT_FALSE(bearerTokenMatches("Bearer  t0k", "t0k"));
    EXPECT_FALSE(bearerTokenMatches("Bearer t0k ", "t0k"));
}

TEST(Security, OriginWithoutAnAllowlistIsTheServersOwnPage) {
    const std::vector<std::string> none;
    EXPECT_TRUE(originAllowed("", "127.0.0.1:8080", none)); // not a browser
    EXPECT_TRUE(originAllowed("http://127.0.0.1:8080", "127.0.0.1:8080", none));
    EXPECT_TRUE(originAllowed("http://LOCALHOST:8080/", "localhost:8080", none));
    EXPECT_FALSE(originAllowed("http://127.0.0.1:8081", "127.0.0.1:8080", none));
    // TLS ended at a proxy in front: the page is https:// on the host the browser asked for.
    EXPECT_TRUE(originAllowed("https://127.0.0.1:8443", "127.0.0.1:8443", none));
    EXPECT_FALSE(originAllowed("https://127.0.0.1:8444", "127.0.0.1:8443", none));
    EXPECT_FALSE(originAllowed("wss://127.0.0.1:8443", "127.0.0.1:8443", none));
    EXPECT_FALSE(originAllowed("null", "127.0.0.1:8080", none));
    EXPECT_FALSE(originAllowed("http://127.0.0.1:8080", "", none));
}

TEST(Security, TheClientBehindATrustedProxyIsTheOneItForwarded) {
    const std::vector<std::string> proxies{"127.0.0.1"};
    EXPECT_EQ(clientAddress("127.0.0.1", "10.0.0.7", proxies), "10.0.0.7");
    // Entries before the last are the client's own claims: the proxy appended the last one.
    EXPECT_EQ(clientAddress("127.0.0.1", "1.2.3.4, 10.0.0.7", proxies), "10.0.0.7");
    EXPECT_EQ(clientAddress("127.0.0.1", " 10.0.0.7 ", proxies), "10.0.0.7");
    EXPECT_EQ(clientAddress("127.0.0.1", "", proxies), "127.0.0.1");
    EXPECT_EQ(clientAddress("127.0.0.1", "1.2.3.4,", proxies), "127.0.0.1");
    // A peer that is not a trusted proxy cannot pick its own rate-limit key.
    EXPECT_EQ(clientAddress("10.9.9.9", "1.2.3.4", proxies), "10.9.9.9");
    EXPECT_EQ(clientAddress("127.0.0.1", "1.2.3.4", {}), "127.0.0.1");
}

TEST(Security, OriginAllowlist) {
    const std::vector<std::string> list{"https://viewer.example.org", "http://a.example:8000"};
    EXPECT_TRUE(originAllowed("https://viewer.example.org", "127.0.0.1:8080", list));
    EXPECT_TRUE(originAllowed("http://A.example:8000", "127.0.0.1:8080", list));
    EXPECT_FALSE(originAllowed("http://127.0.0.1:8080", "127.0.0.1:8080", list));
    EXPECT_FALSE(originAllowed("https://viewer.example.org.evil", "x", list));
    EXPECT_TRUE(originAllowed("http://anything", "x", {"*"}));
}

TEST(UrlPath, Decoding) {
    EXPECT_EQ(decodeUrlPath("/a%20b/%2e%2E"), "/a b/..");
    EXPECT_EQ(decodeUrlPath("/plain"), "/plain");
    EXPECT_FALSE(decodeUrlPath("/bad%2"));
    EXPECT_FALSE(decodeUrlPath("/bad%zz"));
    EXPECT_FALSE(decodeUrlPath("/nul%00"));
}

TEST(ServerOptionsParse, ListenAndOrigins) {
    std::string address;
    unsigned short port = 1;
    parseListen("127.0.0.1:0", address, port);
    EXPECT_EQ(address, "127.0.0.1");
    EXPECT_EQ(port, 0);
    parseListen("[::1]:8080", address, port);
    EXPECT_EQ(address, "::1");
    EXPECT_EQ(port, 8080);
    EXPECT_THROW(parseListen("8080", address, port), Error);
    EXPECT_THROW(parseListen("::1:8080", address, port), Error);
    EXPECT_THROW(parseListen("host:", address, port), Error);

    const char* argv[] = {"svr-server",     "--data",   "d",
                          "--allow-origin", "http://a", "--allow-origin=http://b/,http://c",
                          "--token",        "t"};
    ServerOptions o = parseServerOptions(8, argv, "from-env");
    EXPECT_EQ(o.allowedOrigins, (std::vector<std::string>{"http://a", "http://b", "http://c"}));
    EXPECT_EQ(o.token, "t"); // the option wins over the environment
    const char* argv2[] = {"svr-server", "--data", "d"};
    EXPECT_EQ(parseServerOptions(3, argv2, "from-env").token, "from-env");
    EXPECT_EQ(parseServerOptions(3, argv2, nullptr).token, "");
}

} // namespace
} // namespace svr::net
