#include "net/security.h"

#include <algorithm>
#include <cctype>
#include <cstdint>

namespace svr::net {

bool constantTimeEquals(std::string_view a, std::string_view b) {
    if (a.size() != b.size()) return false;
    volatile std::uint8_t diff = 0; // volatile: no early exit may be compiled in
    for (std::size_t i = 0; i < a.size(); ++i)
        diff = std::uint8_t(diff | (std::uint8_t(a[i]) ^ std::uint8_t(b[i])));
    return diff == 0;
}

bool bearerTokenMatches(std::string_view authorization, const std::string& token) {
    if (token.empty()) return true;
    constexpr std::string_view kScheme = "Bearer ";
    if (authorization.size() < kScheme.size()) return false;
    for (std::size_t i = 0; i < kScheme.size(); ++i) // the scheme is case-insensitive (RFC 7235)
        if (std::tolower((unsigned char)authorization[i]) !=
            std::tolower((unsigned char)kScheme[i]))
            return false;
    return constantTimeEquals(authorization.substr(kScheme.size()), token);
}

namespace {
std::string normalised(std::string_view s) {
    std::string out;
    for (char c : s)
        out += char(std::tolower((unsigned char)c));
    while (!out.empty() && out.back() == '/')
        out.pop_back();
    return out;
}
} // namespace

std::string clientAddress(const std::string& peer, std::string_view forwardedFor,
                          const std::vector<std::string>& trustedProxies) {
    if (forwardedFor.empty() ||
        std::find(trustedProxies.begin(), trustedProxies.end(), peer) == trustedProxies.end())
        return peer;
    std::string_view last = forwardedFor.substr(forwardedFor.rfind(',') + 1);
    while (!last.empty() && (last.front() == ' ' || last.front() == '\t'))
        last.remove_prefix(1);
    while (!last.empty() && (last.back() == ' ' || last.back() == '\t'))
        last.remove_suffix(1);
    if (last.empty() || last.size() > 64) return peer;
    return std::string(last);
}

bool originAllowed(std::string_view origin, std::string_view host,
                   const std::vector<std::string>& allowed) {
    if (origin.empty()) return true;
    const std::string o = normalised(origin);
    if (allowed.empty())
        return !host.empty() && (o == "http://" + normalised(host) || o == "https://" + normalised(host));
    for (const std::string& a : allowed)
        if (a == "*" || normalised(a) == o) return true;
    return false;
}

} // namespace svr::net
