#include "net/static_files.h"

#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "net/http_api.h"

namespace svr::net {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxFileBytes = 64u << 20; // the viewer's files are small

const char* contentType(const std::string& extension) {
    static const std::pair<const char*, const char*> kTypes[] = {
        {".html", "text/html; charset=utf-8"},
        {".htm", "text/html; charset=utf-8"},
        {".js", "text/javascript; charset=utf-8"},
        {".mjs", "text/javascript; charset=utf-8"},
        {".css", "text/css; charset=utf-8"},
        {".json", "application/json"},
        {".map", "application/json"},
        {".svg", "image/svg+xml"},
        {".png", "image/png"},
        {".jpg", "image/jpeg"},
        {".jpeg", "image/jpeg"},
        {".ico", "image/vnd.microsoft.icon"},
        {".wasm", "application/wasm"},
        {".txt", "text/plain; charset=utf-8"},
        {".woff2", "font/woff2"}};
    for (const auto& [ext, type] : kTypes)
        if (extension == ext) return type;
    return "application/octet-stream";
}

int hexValue(char c) {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
}

} // namespace

std::optional<std::string> decodeUrlPath(std::string_view path) {
    std::string out;
    out.reserve(path.size());
    for (std::size_t i = 0; i < path.size(); ++i) {
        if (path[i] != '%') {
            out += path[i];
            continue;
        }
        if (i + 2 >= path.size()) return std::nullopt;
        const int hi = hexValue(path[i + 1]), lo = hexValue(path[i + 2]);
        if (hi < 0 || lo < 0 || (hi == 0 && lo == 0)) return std::nullopt;
        out += char(hi * 16 + lo);
        i += 2;
    }
    return out;
}

StaticFiles::StaticFiles(const std::string& root) {
    if (root.empty()) return;
    std::error_code ec;
    fs::path canonical = fs::canonical(root, ec);
    if (ec || !fs::is_directory(canonical, ec)) throw Error("--web '" + root + "' is not a folder");
    mRoot = canonical.string();
}

StaticFiles::Response StaticFiles::serve(const Request& request, const std::string& path) const {
    if (mRoot.empty()) return jsonError(request, http::status::not_found, "no such page");
    // Each segment must be a plain name: no "..", no hidden files, no backslashes.
    std::string relative = path.substr(1);
    if (relative.empty() || relative.back() == '/') relative += "index.html";
    std::size_t start = 0;
    while (start <= relative.size()) {
        std::size_t slash = relative.find('/', start);
        std::string segment =
            relative.substr(start, slash == std::string::npos ? slash : slash - start);
        if (segment.empty() || segment[0] == '.' || segment.find('\\') != std::string::npos)
            return jsonError(request, http::status::not_found, "no such page");
        if (slash == std::string::npos) break;
        start = slash + 1;
    }
    std::error_code ec;
    fs::path file = fs::canonical(fs::path(mRoot) / relative, ec);
    if (!ec && fs::is_directory(file, ec)) file = fs::canonical(file / "index.html", ec);
    // canonical resolves links: what is served must still lie under the root.
    const std::string f = file.string();
    if (ec || f.compare(0, mRoot.size(), mRoot) != 0 || f.size() <= mRoot.size() ||
        f[mRoot.size()] != '/' || !fs::is_regular_file(file, ec))
        return jsonError(request, http::status::not_found, "no such page");
    const std::uintmax_t bytes = fs::file_size(file, ec);
    if (ec || bytes > kMaxFileBytes)
        return jsonError(request, http::status::internal_server_error, "file cannot be served");
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    if (!in) return jsonError(request, http::status::internal_server_error, "file cannot be read");
    Response res{http::status::ok, request.version()};
    res.set(http::field::server, "svr-server");
    res.set(http::field::content_type, contentType(file.extension().string()));
    res.set(http::field::cache_control, "no-cache");
    res.keep_alive(request.keep_alive());
    if (request.method() == http::verb::head) {
        res.content_length(bytes);
    } else {
        res.body() = s.str();
        res.prepare_payload();
    }
    return res;
}

} // namespace svr::net
