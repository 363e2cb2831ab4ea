// libFuzzer: a dataset's metadata record and node index records (store/store_format.h), what
// opening a dataset reads first: decoded (checksums, format version, every field in range) or
// refused with FormatError / svr::Error.
#include <cstddef>
#include <cstdint>

#include "core/error.h"
#include "store/dataset_metadata.h"
#include "store/store_format.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size < 1) return 0;
    try {
        const svr::DatasetMetadata m = svr::store::decodeMetadataRecord(data + 1, size - 1);
        // The node index of a level of that geometry, from the same bytes.
        const int levels = m.geometry.levelCount;
        if (levels > 0) {
            const int level = data[0] % levels;
            svr::store::decodeNodeIndexRecord(data + 1, size - 1, svr::Method(data[0] % 3), level,
                                              m.geometry.bricks[std::size_t(level)]);
        }
    } catch (const svr::store::FormatError&) {
    } catch (const svr::Error&) {
    }
    try { // a node index on its own, for a small fixed geometry
        svr::store::decodeNodeIndexRecord(data + 1, size - 1, svr::Method(data[0] % 3), 0, {{4, 3, 2}});
    } catch (const svr::store::FormatError&) {
    } catch (const svr::Error&) {
    }
    return 0;
}
