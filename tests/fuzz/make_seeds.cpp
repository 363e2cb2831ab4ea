// Writes the binary seeds of the fuzz corpora (tests/fuzz/corpus/<target>/seed-*) that are
// made by the code itself: brick records of every method and encoding, metadata and node index
// records, and WebSocket client streams (an upgrade, then masked frames of control messages).
// The text seeds (headers, JSON, HTTP requests) are written by hand. Built in the fuzz build;
// tests/fuzz/run.sh --seeds runs it. Deterministic: the same files every time.
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "store/brick_codec.h"
#include "store/dataset_metadata.h"
#include "store/store_format.h"

namespace fs = std::filesystem;
using namespace svr;

namespace {

void write(const fs::path& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
    fs::create_directories(dir);
    std::ofstream f(dir / name, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
}

// The selector byte the brick and metadata targets read first, then the record.
std::vector<std::uint8_t> withSelector(std::uint8_t selector, const std::vector<std::uint8_t>& record) {
    std::vector<std::uint8_t> out{selector};
    out.insert(out.end(), record.begin(), record.end());
    return out;
}

Brick makeBrick(Method method, int level, int style, std::mt19937& rng) {
    Brick b;
    b.key = BrickKey{method, std::uint8_t(level), 1, 0, 2};
    b.edge = 8;
    b.apron = method == Method::Linear ? 1 : 0;
    const std::size_t n = b.voxelCount();
    std::uniform_int_distribution<int> value(0, style == 2 ? 3 : 4095);
    auto v = [&](std::size_t i) {
        return std::uint16_t(style == 1 ? 100 + (i % 40) * 7 : value(rng));
    };
    if (method == Method::Split) {
        b.split.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            SplitVoxel s{};
            s.front = v(i);
            s.back = v(i);
            b.split[i] = s;
        }
    } else {
        b.values.resize(n);
        for (std::size_t i = 0; i < n; ++i)
            b.values[i] = v(i);
    }
    std::uint16_t lo = 0xffff, hi = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const std::uint16_t a = method == Method::Split ? b.split[i].front : b.values[i];
        const std::uint16_t c = method == Method::Split ? b.split[i].back : b.values[i];
        lo = std::min({lo, a, c});
        hi = std::max({hi, a, c});
    }
    b.minValue = lo;
    b.maxValue = hi;
    return b;
}

// RFC 6455 client frame: FIN, opcode, masked payload.
std::vector<std::uint8_t> clientFrame(std::uint8_t opcode, const std::string& payload) {
    std::vector<std::uint8_t> f{std::uint8_t(0x80 | opcode)};
    const std::size_t n = payload.size();
    if (n < 126) {
        f.push_back(std::uint8_t(0x80 | n));
    } else {
        f.push_back(0x80 | 126);
        f.push_back(std::uint8_t(n >> 8));
        f.push_back(std::uint8_t(n));
    }
    const std::uint8_t mask[4] = {0x12, 0x34, 0x56, 0x78};
    f.insert(f.end(), mask, mask + 4);
    for (std::size_t i = 0; i < n; ++i)
        f.push_back(std::uint8_t(payload[i]) ^ mask[i % 4]);
    return f;
}

} // namespace

int main(int argc, char** argv) {
    if (argc != 2) {
        std::fprintf(stderr, "usage: make_seeds CORPUS_DIR (tests/fuzz/corpus)\n");
        return 2;
    }
    const fs::path corpus = argv[1];
    std::mt19937 rng(7);
    int n = 0;
    for (int m = 0; m < kMethodCount; ++m)
        for (int style = 0; style < 3; ++style) {
            const int level = m == int(Method::Nearest) ? style % 2 : 1; // split and linear level 0 are not stored
            const Brick b = makeBrick(Method(m), level, style, rng);
            const store::EncodedBrick e = store::encodeBrick(b);
            const std::uint8_t selector = std::uint8_t(m | (level << 2));
            write(corpus / "fuzz_brick_decoder", "seed-" + std::to_string(n++), withSelector(selector, e.record));
        }
    { // a uniform brick
        Brick b = makeBrick(Method::Nearest, 1, 2, rng);
        b.uniform = true;
        b.uniformValue = 2;
        b.minValue = b.maxValue = 2;
        b.values.clear();
        write(corpus / "fuzz_brick_decoder", "seed-uniform", withSelector(1 | (1 << 2), store::encodeBrick(b).record));
    }
    DatasetMetadata meta;
    meta.volume.dims = {40, 33, 20};
    meta.volume.spacing = {0.5, 0.75, 1.25};
    meta.volume.storedBits = 16;
    meta.volume.sourceType = VoxelType::Int16;
    meta.volume.mapping.slope = 0.5;
    meta.volume.mapping.intercept = -1024;
    meta.volume.mapping.unit = "HU";
    meta.volume.name = "seed";
    meta.geometry = makeLevelGeometry(meta.volume.dims, 8);
    meta.histogram.assign(256, 3);
    meta.maxStored = 4095;
    meta.build = {{"threshold", 10}};
    write(corpus / "fuzz_dataset_metadata", "seed-metadata", withSelector(1, store::encodeMetadataRecord(meta)));
    std::vector<NodeInfo> nodes(4 * 3 * 2);
    for (std::size_t i = 0; i < nodes.size(); ++i) {
        nodes[i].flags = NodeInfo::kNodeExists | (i % 3 == 0 ? NodeInfo::kNodeUniform : 0);
        nodes[i].minValue = std::uint16_t(i);
        nodes[i].maxValue = std::uint16_t(i * 10);
    }
    write(corpus / "fuzz_dataset_metadata", "seed-node-index",
          withSelector(1, store::encodeNodeIndexRecord(Method::Nearest, 0, {{4, 3, 2}}, nodes)));
    const std::string upgrade =
        "GET /api/v1/stream?session=s1 HTTP/1.1\r\nHost: 127.0.0.1:8080\r\nUpgrade: websocket\r\n"
        "Connection: Upgrade\r\nSec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\n"
        "Sec-WebSocket-Version: 13\r\n\r\n";
    const std::vector<std::string> messages = {
        R"({"type": "hello", "dataset": "ct", "view": {"size": [160, 120]}, "settings": {"stillDelayMs": 50}})",
        R"({"type": "camera", "seq": 1, "time": 1001, "camera": {"position": [124, 20, 40], "focalPoint": [24, 20, 16], "viewUp": [0, 0, 1]}})",
        R"({"type": "interaction", "state": "start"})",
        R"({"type": "transferFunction", "transferFunction": {"preset": "ct-bone"}})",
        R"({"type": "viewport", "width": 320, "height": 240})"};
    std::vector<std::uint8_t> stream(upgrade.begin(), upgrade.end());
    for (const std::string& m : messages) {
        const auto f = clientFrame(0x1, m);
        stream.insert(stream.end(), f.begin(), f.end());
    }
    const auto ping = clientFrame(0x9, "ping");
    stream.insert(stream.end(), ping.begin(), ping.end());
    const auto close = clientFrame(0x8, std::string("\x03\xe8", 2));
    stream.insert(stream.end(), close.begin(), close.end());
    write(corpus / "fuzz_websocket_server", "seed-session", stream);
    write(corpus / "fuzz_websocket_server", "seed-upgrade-only",
          std::vector<std::uint8_t>(upgrade.begin(), upgrade.end()));
    std::printf("make_seeds: wrote the binary seeds under %s\n", corpus.string().c_str());
    return 0;
}
