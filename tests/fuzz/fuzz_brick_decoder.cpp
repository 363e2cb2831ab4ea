// libFuzzer: the brick record decoder (store/brick_codec.h) on any bytes, for a key of each
// method and a few levels taken from the input: decoded (its checksums matched) or refused
// with FormatError; LZO runs only as lzo1x_decompress_safe into an exact-size buffer.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "store/brick_codec.h"
#include "store/store_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    svr::BrickKey key;
    key.method = svr::Method(data[0] % svr::kMethodCount);
    key.level = std::uint8_t((data[0] >> 2) % 6);
    key.x = 1; // the seeds' key (the record names its key, and a record under another is refused)
    key.z = 2;
    try {
        const svr::Brick b = svr::store::decodeBrick(data + 1, size - 1, key);
        (void)svr::store::nodeInfoOf(b);
    } catch (const svr::store::FormatError&) {
    } catch (const svr::Error&) {
    }
    return 0;
}
