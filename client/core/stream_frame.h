// The stream's binary frame (docs/PROTOCOL.md, "Server -> client") as a client reads it:
//
//   +----------------+---------------------------+------------------------------+
//   | n: 4 bytes, BE | n bytes: JSON header      | the image: JPEG, or PNG      |
//   +----------------+---------------------------+------------------------------+
//
// One parser for svr-client, svr-loadtest and the test stream client.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace svr::client {

struct FrameMessage {
    nlohmann::json header; // {"type": "frame", "seq", "input", "kind", "final", ...}
    std::string image;     // the encoded image as it came
};

// svr::Error (one line) for a message shorter than its length prefix, a header longer than
// the message, a header that is not a JSON object, or a header without "type": "frame".
FrameMessage parseFrameMessage(std::string_view binary);

} // namespace svr::client
