// The stream at /api/v1/stream (docs/PROTOCOL.md): after the upgrade, a hello carrying the
// token, then JSON control messages from the client and binary frames (a small JSON header,
// then the JPEG or PNG) from the server. Interactive frames while input arrives, refinement
// to a frame marked final once the view is still; the latest input wins, one write is in
// flight, one slot holds the newest unsent interactive frame, and a final frame is never
// dropped.
#pragma once

#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>

#include "net/server_context.h"

namespace svr::net {

// Takes over an accepted upgrade request (the Origin is checked and a place reserved with
// ServerContext::reserveStreamSession by the caller; the session gives it back when it ends)
// and runs the session until the client or the server closes it.
void runWebsocketSession(boost::beast::tcp_stream&& stream, ServerContext& context,
                         boost::beast::http::request<boost::beast::http::string_body> request);

// Closes every stream session of `context` with `going_away` (SIGTERM/SIGINT); returns at once.
void closeAllStreams(ServerContext& context);

} // namespace svr::net
