// The HOST[:PORT] part of a server URL, as both clients take it: IPv6 in brackets
// ([::1]:8080), a port 1..65535; and the Host header back (IPv6 bracketed again).
#pragma once

#include <optional>
#include <string>

namespace svr::client {

struct HostPort {
    std::string host;                   // as given, IPv6 without brackets
    std::optional<unsigned short> port; // absent: the caller's default
};

// svr::Error "'URL': problem" (`url` only names the input in messages).
HostPort parseAuthority(const std::string& authority, const std::string& url);

std::string hostHeader(const std::string& host, unsigned short port);

} // namespace svr::client
