#include "client/core/stream_frame.h"

#include <cstdint>

#include "core/error.h"

namespace svr::client {

FrameMessage parseFrameMessage(std::string_view data) {
    if (data.size() < 4)
        throw Error("frame: " + std::to_string(data.size()) +
                    " bytes, shorter than its 4-byte length prefix");
    const std::size_t n =
        (std::size_t(std::uint8_t(data[0])) << 24) | (std::size_t(std::uint8_t(data[1])) << 16) |
        (std::size_t(std::uint8_t(data[2])) << 8) | std::size_t(std::uint8_t(data[3]));
    if (n > data.size() - 4)
        throw Error("frame: a header of " + std::to_string(n) + " bytes in a message of " +
                    std::to_string(data.size()) + " bytes");
    FrameMessage m;
    m.header = nlohmann::json::parse(data.substr(4, n), nullptr, false);
    if (m.header.is_discarded() || !m.header.is_object())
        throw Error("frame: the header is not a JSON object");
    if (m.header.value("type", "") != "frame")
        throw Error("frame: the header's type is not \"frame\"");
    m.image.assign(data.substr(4 + n));
    return m;
}

} // namespace svr::client
