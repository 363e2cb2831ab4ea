# Sourced by the project's scripts and script tests: starts svr-server in the background and
# waits (at most 30 s) for its first line, "svr-server listening on http://ADDR:PORT/".
#   start_server BIN_DIR OUT_FILE LOG_FILE [svr-server options...]
# Sets server_pid and server_port; returns 1 with the server's last log lines on stderr when
# it exits or does not say it listens in time.
start_server() {
    local bin=$1 out=$2 log=$3
    shift 3
    "$bin/svr-server" "$@" >"$out" 2>"$log" &
    server_pid=$!
    server_port=""
    local _
    for _ in $(seq 1 300); do
        server_port=$(sed -n 's|^svr-server listening on http://.*:\([0-9]*\)/$|\1|p' "$out")
        [ -n "$server_port" ] && return 0
        kill -0 "$server_pid" 2>/dev/null || break
        sleep 0.1
    done
    echo "svr-server did not start: $(tail -3 "$log")" >&2
    return 1
}
