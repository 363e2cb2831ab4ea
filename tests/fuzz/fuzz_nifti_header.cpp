// libFuzzer: the NIfTI-1 header parser, the label-name text and the MRIcron LUT parsers
// (readers/nifti_reader.h) on any bytes: parsed or refused with svr::Error, nothing else.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "readers/nifti_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view bytes(reinterpret_cast<const char*>(data), size);
    volatile bool looksLike = svr::looksLikeNifti(bytes);
    (void)looksLike;
    try {
        svr::parseNiftiHeader(bytes, "fuzz.nii"); // and the refusal of bytes that are not one
    } catch (const svr::Error&) {
    }
    try {
        svr::parseLabelNames(bytes, "fuzz.txt");
    } catch (const svr::Error&) {
    }
    try {
        svr::parseMricronLut(bytes, "fuzz.lut");
    } catch (const svr::Error&) {
    }
    return 0;
}
