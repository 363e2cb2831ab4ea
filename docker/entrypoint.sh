#!/bin/bash
# The svr images' entrypoint: svr-server on $SVR_DATA (/data) with the viewer in $SVR_WEB,
# listening on $SVR_LISTEN (default 127.0.0.1:8080; containers use host networking, so the
# address is the host's). Arguments are extra svr-server options (--token, --render-workers, ...).
# `svr-entrypoint svr-preprocess ARGS` (or any other command) runs that instead.
set -e
case "${1:-}" in
    svr-preprocess|svr-server|bash|sh) exec "$@" ;;
esac
exec /usr/local/bin/svr-server --data "${SVR_DATA:-/data}" --web "${SVR_WEB:-/srv/svr/web}" \
     --listen "${SVR_LISTEN:-127.0.0.1:8080}" "$@"
