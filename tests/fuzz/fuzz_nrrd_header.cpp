// libFuzzer: the NRRD header parser (readers/nrrd_reader.h) on any bytes. A header is parsed
// or refused with svr::Error; nothing else may escape, crash or trip a sanitizer.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "readers/nrrd_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    try {
        const svr::NrrdHeader h =
            svr::parseNrrdHeader(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.nrrd");
        // What a reader does next with a header: its sizes must be usable.
        volatile std::int64_t voxels = h.dims[0] * h.dims[1] * h.dims[2];
        (void)voxels;
    } catch (const svr::Error&) {
    }
    return 0;
}
