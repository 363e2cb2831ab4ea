// libFuzzer: the view JSON (render/view_json.h, what POST /api/v1/render and every stream
// message carry) and every WebSocket control message (net/stream_messages.h) on any text:
// parsed, or refused with svr::Error; a parsed view validates or is refused the same way.
#include <cstddef>
#include <cstdint>
#include <string>

#include "core/error.h"
#include "net/stream_messages.h"
#include "render/renderer.h"
#include "render/view_json.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    const svr::View defaults;
    try {
        const svr::View v = svr::parseViewText(text, defaults, "fuzz", {"dataset", "format", "quality"});
        svr::validate(v, "fuzz");
        (void)svr::viewToJson(v).dump();
    } catch (const svr::Error&) {
    }
    try {
        const svr::net::ClientMessage m = svr::net::parseClientMessage(text);
        // What the session does with a message: a view over the current one, settings over
        // the current ones.
        if (m.view) {
            const svr::View v = svr::parseView(*m.view, defaults, "message");
            svr::validate(v, "message");
        }
        if (m.settings) svr::net::applySettings(*m.settings, svr::net::StreamSettings{});
    } catch (const svr::Error&) {
    }
    return 0;
}
