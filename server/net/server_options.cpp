#include "net/server_options.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <map>
#include <thread>
#include <vector>

#include <boost/asio/ip/address.hpp>

#include "core/args.h"
#include "core/error.h"
#if defined(SVR_WITH_CUDA_RENDERER)
#include "cuda/cuda_renderer.h"
#include "cuda/device_check.h"
#endif

namespace svr::net {

const char* const kServerUsage =
    "usage: svr-server --data DIR [--listen 127.0.0.1:8080] [--backend auto|cpu|cuda]\n"
    "                  [--token T | env SVR_TOKEN] [--allow-origin ORIGIN ...] [--max-sessions N]\n"
    "                  [--web DIR] [--io-threads N] [--gpus all|N|D,D,...] [--workers N]\n"
    "                  [--concurrent-frames N] [--host-cache MB] [--gpu-memory MB]\n"
    "                  [--max-body BYTES] [--max-image-side N] [--write-timeout MS]\n"
    "                  [--max-message BYTES] [--rate-limit N] [--name NAME]\n"
    "                  [--trusted-proxy ADDR,...]\n";

namespace {

std::int64_t boundedInteger(const Args& args, const std::string& name, std::int64_t fallback,
                            std::int64_t lo, std::int64_t hi) {
    std::int64_t v = args.integer(name, fallback);
    if (v < lo || v > hi)
        throw Error("--" + name + " must be " + std::to_string(lo) + ".." + std::to_string(hi) +
                    " (got " + std::to_string(v) + ")");
    return v;
}

// "a,b,,c" -> {"a", "b", "", "c"}: the items of an option's comma-separated list, empty ones
// kept (each option says what an empty item means).
std::vector<std::string> commaItems(const std::string& list) {
    std::vector<std::string> items;
    std::size_t start = 0;
    for (;;) {
        const std::size_t comma = list.find(',', start);
        items.push_back(list.substr(start, comma == std::string::npos ? comma : comma - start));
        if (comma == std::string::npos) return items;
        start = comma + 1;
    }
}

// Args keeps the last value of an option; --allow-origin may be repeated, so its values are
// taken out of argv first (and a comma-separated list is accepted too).
std::vector<std::string> takeOrigins(int argc, const char* const* argv,
                                     std::vector<const char*>& rest) {
    std::vector<std::string> origins;
    auto add = [&origins](const std::string& list) {
        for (std::string one : commaItems(list)) {
            if (one.empty()) throw Error("--allow-origin needs an origin such as http://host:port");
            if (one != "*" && one.find("://") == std::string::npos)
                throw Error("--allow-origin '" + one + "' is not an origin (scheme://host[:port])");
            while (!one.empty() && one.back() == '/')
                one.pop_back(); // browsers send no slash
            origins.push_back(one);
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
                    "web", "io-threads", "gpus", "workers", "concurrent-frames", "name", "trusted-proxy", "host-cache", "gpu-memory", "max-body",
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
    o.framesAtOnce = unsigned(boundedInteger(args, "concurrent-frames", o.framesAtOnce, 0, 256));
    o.cpuWorkers = unsigned(boundedInteger(args, "workers", o.cpuWorkers, 1, 256));
    if (auto gpus = args.optionalStr("gpus")) {
        parseGpus(*gpus, -1); // the form only; the devices are checked when the GPUs are opened
        o.gpus = *gpus;
    }
    if (o.backend == "cpu" && !o.gpus.empty())
        throw Error("--gpus needs the CUDA backend (--backend cuda or auto); the CPU backend "
                    "takes --workers N");
    if (o.backend == "cuda" && args.has("workers"))
        throw Error("--workers is for the CPU backend; on the GPU use --gpus all|N|D,D,...");
    o.name = args.str("name", "");
    if (auto proxies = args.optionalStr("trusted-proxy"))
        for (const std::string& one : commaItems(*proxies)) {
            boost::system::error_code ec;
            const auto address = boost::asio::ip::make_address(one, ec);
            if (ec)
                throw Error("--trusted-proxy '" + one + "' is not an IP address (give the proxy's "
                            "address as the server sees it, e.g. 127.0.0.1)");
            o.trustedProxies.push_back(address.to_string());
        }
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

std::vector<int> parseGpus(const std::string& text, int deviceCount) {
    auto fail = [&text](const std::string& why) {
        return Error("--gpus '" + text + "': " + why +
                     " (use all, a count such as 2, or devices such as 0,1 or 0,0)");
    };
    std::vector<int> devices;
    const bool check = deviceCount >= 0;
    const std::string have = deviceCount == 0   ? "this machine has no GPU"
                             : deviceCount == 1 ? "this machine has 1 GPU (device 0)"
                                                : "this machine has " + std::to_string(deviceCount) +
                                                      " GPUs (devices 0.." +
                                                      std::to_string(deviceCount - 1) + ")";
    if (text == "all") {
        for (int d = 0; d < deviceCount; ++d)
            devices.push_back(d);
        if (check && devices.empty()) throw fail(have);
        return devices;
    }
    if (text.find(',') == std::string::npos) { // a count
        std::int64_t n = 0;
        try {
            n = parseInteger(text, "--gpus");
        } catch (const Error&) {
            throw fail("not a count");
        }
        if (n < 1 || n > 256) throw fail("the count must be 1..256");
        if (check && n > deviceCount) throw fail(have);
        for (int d = 0; d < int(n); ++d)
            devices.push_back(d);
        return devices;
    }
    for (const std::string& one : commaItems(text)) {
        if (!one.empty()) { // "1," is the list of device 1 alone
            std::int64_t d = -1;
            try {
                d = parseInteger(one, "--gpus");
            } catch (const Error&) {
                throw fail("'" + one + "' is not a device number");
            }
            if (d < 0) throw fail("a device number is 0 or more");
            if (check && d >= deviceCount) throw fail("device " + one + " does not exist: " + have);
            if (d > 255) throw fail("device " + one + " is out of range");
            devices.push_back(int(d));
        }
    }
    if (devices.empty()) throw fail("no device");
    if (devices.size() > 256) throw fail("at most 256 workers");
    return devices;
}

namespace {

// --workers CPU renderers sharing the machine's hardware threads.
std::vector<WorkerRenderer> cpuWorkers(const ServerOptions& options) {
    const unsigned hardware = std::max(1u, std::thread::hardware_concurrency());
    const unsigned threads = std::max(1u, hardware / options.cpuWorkers);
    std::vector<WorkerRenderer> workers;
    for (unsigned i = 0; i < options.cpuWorkers; ++i)
        workers.push_back({"cpu:" + std::to_string(i), makeRenderer("cpu", threads)});
    return workers;
}

#if defined(SVR_WITH_CUDA_RENDERER)
// One CUDA renderer per --gpus entry; a device named twice gets two workers ("cuda:0",
// "cuda:0.1"), each with its own brick pool of --gpu-memory.
std::vector<WorkerRenderer> cudaWorkers(const ServerOptions& options) {
    const std::vector<int> devices =
        options.gpus.empty() ? std::vector<int>{0} : parseGpus(options.gpus, cuda::deviceCount());
    std::vector<WorkerRenderer> workers;
    std::map<int, int> seen;
    for (int d : devices) {
        cuda::CudaRendererOptions cudaOptions;
        cudaOptions.poolBytes = options.gpuMemoryBytes;
        cudaOptions.device = d;
        const int k = seen[d]++;
        workers.push_back({"cuda:" + std::to_string(d) + (k ? "." + std::to_string(k) : ""),
                           cuda::makeCudaRenderer(cudaOptions)});
    }
    return workers;
}
#endif

} // namespace

std::vector<WorkerRenderer> makeServerRenderers(const ServerOptions& options, std::string& note) {
    if (options.backend == "cpu") return cpuWorkers(options);
#if defined(SVR_WITH_CUDA_RENDERER)
    if (options.backend == "cuda") return cudaWorkers(options);
    try {
        return cudaWorkers(options);
    } catch (const std::exception& e) {
        note = std::string("no usable GPU (") + e.what() + "): using the CPU backend";
    }
#else
    if (options.backend == "cuda") makeRenderer("cuda"); // throws: its error says what to do
    note = "this build has no CUDA backend: using the CPU backend";
#endif
    return cpuWorkers(options);
}

} // namespace svr::net
