#include "net/server_options.h"

#include <cstring>
#include <limits>
#include <vector>

#include "core/args.h"
#include "core/error.h"
#if defined(SVR_WITH_CUDA_RENDERER)
#include "cuda/cuda_renderer.h"
#endif

namespace svr::net {

const char* const kServerUsage =
    "usage: svr-server --data DIR [--listen 127.0.0.1:8080] [--backend auto|cpu|cuda]\n"
    "                  [--token T | env SVR_TOKEN] [--allow-origin ORIGIN ...] [--max-sessions N]\n"
    "                  [--web DIR] [--io-threads N] [--render-workers N] [--host-cache MB]\n"
    "                  [--gpu-memory MB] [--max-body BYTES] [--max-image-side N]\n"
    "                  [--write-timeout MS] [--max-message BYTES] [--rate-limit N]\n";

namespace {

std::int64_t boundedInteger(const Args& args, const std::string& name, std::int64_t fallback,
                            std::int64_t lo, std::int64_t hi) {
    std::int64_t v = args.integer(name, fallback);
    if (v < lo || v > hi)
        throw Error("--" + name + " must be " + std::to_string(lo) + ".." + std::to_string(hi) +
                    " (got " + std::to_string(v) + ")");
    return v;
}

// Args keeps the last value of an option; --allow-origin may be repeated, so its values are
// taken out of argv first (and a comma-separated list is accepted too).
std::vector<std::string> takeOrigins(int argc, const char* const* argv,
                                     std::vector<const char*>& rest) {
    std::vector<std::string> origins;
    auto add = [&origins](std::string list) {
        std::size_t start = 0;
        for (;;) {
            std::size_t comma = list.find(',', start);
            std::string one =
                list.substr(start, comma == std::string::npos ? comma : comma - start);
            if (one.empty()) throw Error("--allow-origin needs an origin such as http://host:port");
            if (one != "*" && one.find("://") == std::string::npos)
                throw Error("--allow-origin '" + one + "' is not an origin (scheme://host[:port])");
            while (!one.empty() && one.back() == '/')
                one.pop_back(); // browsers send no slash
            origins.push_back(one);
            if (comma == std::string::npos) break;
            start = comma + 1;
        }
    };
    rest.push_back(argv[0]);
    for (int i = 1; i < argc; ++i) {
        const char* a = argv[i];
        if (std::strcmp(a, "--allow-origin") == 0) {
            if (i + 1 >= argc) throw Error("option --allow-origin needs a value");
            add(argv[++i]);
        } else if (std::strncmp(a, "--allow-origin=", 15) == 0) {
            add(a + 15);
        } else {
            rest.push_back(a);
        }
    }
    return origins;
}

} // namespace

void parseListen(const std::string& text, std::string& address, unsigned short& port) {
    std::string host, portText;
    if (!text.empty() && text[0] == '[') { // [v6]:port
        auto close = text.find(']');
        if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
            throw Error("--listen '" + text + "': expected [ADDRESS]:PORT");
        host = text.substr(1, close - 1);
        portText = text.substr(close + 2);
    } else {
        auto colon = text.rfind(':');
        if (colon == std::string::npos || text.find(':') != colon)
            throw Error("--listen '" + text + "': expected ADDRESS:PORT, e.g. 127.0.0.1:8080");
        host = text.substr(0, colon);
        portText = text.substr(colon + 1);
    }
    if (host.empty()) throw Error("--listen '" + text + "': the address is empty");
    std::int64_t p = parseInteger(portText, "--listen port");
    if (p < 0 || p > 65535) throw Error("--listen '" + text + "': the port must be 0..65535");
    address = host == "localhost" ? "127.0.0.1" : host;
    port = static_cast<unsigned short>(p);
}

ServerOptions parseServerOptions(int argc, const char* const* argv, const char* environmentToken) {
    std::vector<const char*> rest;
    ServerOptions o;
    o.allowedOrigins = takeOrigins(argc, argv, rest);
    Args args(int(rest.size()), rest.data(), {"help"});
    args.allowOnly({"help", "data", "listen", "backend", "token", "max-sessions", "max-connections",
                    "web", "io-threads", "render-workers", "host-cache", "gpu-memory", "max-body",
                    "max-image-side", "write-timeout", "max-message", "rate-limit"});
    if (!args.positionals().empty())
        throw Error("unexpected argument '" + args.positionals()[0] + "'\n" + kServerUsage);
    if (!args.has("data")) throw Error(std::string("--data DIR is required\n") + kServerUsage);
    o.dataDir = args.required("data");
    if (o.dataDir.empty()) throw Error("--data DIR must not be empty");
    if (auto listen = args.optionalStr("listen")) parseListen(*listen, o.listenAddress, o.port);
    o.backend = args.str("backend", "auto");
    if (o.backend != "auto" && o.backend != "cpu" && o.backend != "cuda")
        throw Error("--backend '" + o.backend + "': use auto, cpu or cuda");
    if (auto token = args.optionalStr("token")) {
        if (token->empty()) throw Error("--token must not be empty (leave it out for no token)");
        o.token = *token;
    } else if (environmentToken && *environmentToken) {
        o.token = environmentToken;
    }
    o.maxSessions = int(boundedInteger(args, "max-sessions", o.maxSessions, 1, 100000));
    o.maxConnections = int(boundedInteger(args, "max-connections", o.maxConnections, 1, 1000000));
    o.rateLimit = double(boundedInteger(args, "rate-limit", std::int64_t(o.rateLimit), 0, 1000000));
    o.webDir = args.str("web", "");
    o.ioThreads = unsigned(boundedInteger(args, "io-threads", o.ioThreads, 1, 256));
    o.renderWorkers = unsigned(boundedInteger(args, "render-workers", o.renderWorkers, 0, 256));
    const std::int64_t maxMb = std::int64_t(1) << 30; // a petabyte: any real machine fits
    o.hostCacheBytes = std::uint64_t(boundedInteger(args, "host-cache",
                                                    std::int64_t(o.hostCacheBytes >> 20), 1, maxMb))
                       << 20;
    o.gpuMemoryBytes = std::uint64_t(boundedInteger(
                           args, "gpu-memory", std::int64_t(o.gpuMemoryBytes >> 20), 64, maxMb))
                       << 20;
    o.maxHttpBody = std::size_t(
        boundedInteger(args, "max-body", std::int64_t(o.maxHttpBody), 1024, std::int64_t(1) << 30));
    o.maxImageSide = int(boundedInteger(args, "max-image-side", o.maxImageSide, 1, 4096));
    // A stream client that does not take a frame within this many ms is dropped.
    o.writeTimeout = std::chrono::milliseconds(
        boundedInteger(args, "write-timeout", std::int64_t(o.writeTimeout.count()), 100, 600000));
    o.maxWsMessage = std::size_t(boundedInteger(args, "max-message", std::int64_t(o.maxWsMessage),
                                                1024, std::int64_t(1) << 30));
    return o;
}

std::unique_ptr<Renderer> makeServerRenderer(const ServerOptions& options, std::string& note) {
    if (options.backend == "cpu") return makeRenderer("cpu");
#if defined(SVR_WITH_CUDA_RENDERER)
    cuda::CudaRendererOptions cudaOptions;
    cudaOptions.poolBytes = options.gpuMemoryBytes;
    if (options.backend == "cuda") return cuda::makeCudaRenderer(cudaOptions);
    try {
        return cuda::makeCudaRenderer(cudaOptions);
    } catch (const std::exception& e) {
        note = std::string("no usable GPU (") + e.what() + "): using the CPU backend";
    }
#else
    if (options.backend == "cuda") return makeRenderer("cuda"); // its error says what to do
    note = "this build has no CUDA backend: using the CPU backend";
#endif
    return makeRenderer("cpu");
}

} // namespace svr::net
