// The web viewer's files (--web DIR) served at /: index.html for a folder, a content type by
// extension, and nothing outside DIR (no "..", no link out of it, no hidden files).
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

namespace svr::net {

// %XX-decodes a URL path; nullopt for a bad escape or an encoded NUL.
std::optional<std::string> decodeUrlPath(std::string_view path);

class StaticFiles {
public:
    using Request = boost::beast::http::request<boost::beast::http::string_body>;
    using Response = boost::beast::http::response<boost::beast::http::string_body>;

    // An empty `root` serves nothing (every path is 404).
    explicit StaticFiles(const std::string& root);

    // GET or HEAD of `path` (decoded, without the query).
    Response serve(const Request& request, const std::string& path) const;

private:
    std::string mRoot; // canonical, empty when off
};

} // namespace svr::net
