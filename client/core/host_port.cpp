#include "client/core/host_port.h"

#include <cstdint>

#include "core/args.h"
#include "core/error.h"

namespace svr::client {

HostPort parseAuthority(const std::string& authority, const std::string& url) {
    HostPort a;
    std::string portText;
    bool colon = false;
    if (!authority.empty() && authority[0] == '[') { // [::1]:8080
        const auto close = authority.find(']');
        if (close == std::string::npos) throw Error("'" + url + "': unclosed '[' in the host");
        a.host = authority.substr(1, close - 1);
        if (close + 1 < authority.size()) {
            if (authority[close + 1] != ':') throw Error("'" + url + "': expected ':' after ']'");
            colon = true;
            portText = authority.substr(close + 2);
        }
    } else {
        const auto at = authority.rfind(':');
        a.host = authority.substr(0, at);
        if (at != std::string::npos) {
            colon = true;
            portText = authority.substr(at + 1);
        }
    }
    if (a.host.empty()) throw Error("'" + url + "': no host (ws://HOST:PORT)");
    if (colon) {
        const std::int64_t port = parseInteger(portText, "'" + url + "' port");
        if (port < 1 || port > 65535) throw Error("'" + url + "': the port must be 1..65535");
        a.port = (unsigned short)port;
    }
    return a;
}

std::string hostHeader(const std::string& host, unsigned short port) {
    const bool v6 = host.find(':') != std::string::npos;
    return (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

} // namespace svr::client
