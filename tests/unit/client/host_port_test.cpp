// The HOST[:PORT] of a server URL both clients parse, and the Host header made from it.
#include "client/core/host_port.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace svr::client {
namespace {

TEST(HostPort, NamesAddressesAndPorts) {
    HostPort a = parseAuthority("127.0.0.1:8080", "ws://127.0.0.1:8080");
    EXPECT_EQ(a.host, "127.0.0.1");
    EXPECT_EQ(a.port, 8080);
    a = parseAuthority("viewer.example.org", "u");
    EXPECT_EQ(a.host, "viewer.example.org");
    EXPECT_FALSE(a.port.has_value());
    a = parseAuthority("[::1]:9000", "u");
    EXPECT_EQ(a.host, "::1");
    EXPECT_EQ(a.port, 9000);
    a = parseAuthority("[::1]", "u");
    EXPECT_EQ(a.host, "::1");
    EXPECT_FALSE(a.port.has_value());
}

TEST(HostPort, MalformedAuthoritiesSayWhatIsWrong) {
    for (const char* bad : {"", ":80", "h:0", "h:99999", "h:x", "h:", "[::1", "[::1]80", "[]:80"})
        EXPECT_THROW(parseAuthority(bad, "ws://x"), Error) << bad;
    try {
        parseAuthority("[::1", "ws://[::1");
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("'ws://[::1'"), std::string::npos) << e.what();
    }
}

TEST(HostPort, HostHeadersBracketIpv6) {
    EXPECT_EQ(hostHeader("127.0.0.1", 8080), "127.0.0.1:8080");
    EXPECT_EQ(hostHeader("::1", 9000), "[::1]:9000");
}

} // namespace
} // namespace svr::client
