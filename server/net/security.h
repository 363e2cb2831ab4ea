// The server's checks on who may talk to it: the shared token (compared in constant time, so
// the time taken says nothing about how much of a guess was right) and the Origin of browser
// requests (a page on another site must not drive the stream with the user's network access).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace svr::net {

// Equal lengths and bytes; the time depends only on the lengths.
bool constantTimeEquals(std::string_view a, std::string_view b);

// True when no token is configured, or `authorization` is "Bearer TOKEN" with the right token.
bool bearerTokenMatches(std::string_view authorization, const std::string& token);

// The Origin rule of the stream upgrade. An absent Origin (not a browser) passes. With an
// allowlist the Origin must be one of it ("*" allows any); without one it must be the server's
// own page: "http://" or "https://" (TLS ended at a proxy) + the Host header. Compared without
// case, a trailing '/' ignored.
// The client a request is counted for (the rate limit): the peer's address, or, when the peer
// is one of `trustedProxies` and the request has X-Forwarded-For, the address that proxy saw
// (the list's last entry; entries before it are the client's own claims).
std::string clientAddress(const std::string& peer, std::string_view forwardedFor,
                          const std::vector<std::string>& trustedProxies);

bool originAllowed(std::string_view origin, std::string_view host,
                   const std::vector<std::string>& allowed);

} // namespace svr::net
