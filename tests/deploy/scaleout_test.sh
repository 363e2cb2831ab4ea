#!/usr/bin/env bash
# Three svr-servers (CPU backend) behind nginx on loopback, started by docker/run-local.sh as a
# user would: svr-loadtest with 6 stream sessions and 2 HTTP render clients through nginx, and
# 3 s in, the server holding the most sessions is killed with kill -9. Checks:
#   - the sessions spread over at least two servers (nginx's hash of their ?session= ids);
#   - every session of the killed server reconnected through nginx, got its picture (a final
#     frame) back from another server, and finished; the other sessions saw no error and no
#     reconnect;
#   - every HTTP render answered 200, the kill included (nginx retries on another server);
# then TLS at nginx: the viewer over https:// and wss:// in headless Chromium shows a final
# frame (tests/deploy/tls_viewer_check.mjs), and an https:// render gives a PNG.
# Usage: scaleout_test.sh BIN_DIR   (exit 77: nginx, node or Chromium's test kit is missing)
set -euo pipefail
bin=$(cd "${1:?usage: scaleout_test.sh BIN_DIR}" && pwd)
root=$(cd "$(dirname "$0")/../.." && pwd)
skip() { echo "SKIP: $*"; exit 77; }
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || skip "nginx is missing (scripts/install-deps.sh test installs nginx-light)"
command -v node >/dev/null || skip "node is missing (scripts/install-deps.sh test installs nodejs)"
command -v openssl >/dev/null || skip "openssl is missing"

work=$(mktemp -d /tmp/svr-scaleout.XXXXXX)
runner=""
cleanup() {
    local rc=$?
    [ -n "$runner" ] && kill -TERM "$runner" 2>/dev/null && wait "$runner" 2>/dev/null || true
    if [ $rc -ne 0 ] && [ $rc -ne 77 ]; then
        for f in "$work"/run/*.log "$work"/*.txt; do
            [ -f "$f" ] && { echo "--- $f"; tail -15 "$f"; }
        done
    fi
    rm -rf "$work"
    exit $rc
}
trap cleanup EXIT

"$bin/svr-preprocess" build phantom:ct:64x64x48 -o "$work/data/ct" --quiet >/dev/null
"$root/docker/run-local.sh" --data "$work/data" --servers 3 --port 0 --tls-port 0 --server-port 0 \
    --work "$work/run" --bin "$bin" -- --backend cpu --rate-limit 0 --concurrent-frames 1 \
    >"$work/run.txt" 2>&1 &
runner=$!
for _ in $(seq 1 300); do
    grep -q '^ready ' "$work/run.txt" 2>/dev/null && break
    kill -0 "$runner" 2>/dev/null || { echo "FAIL: run-local.sh exited: $(tail -3 "$work/run.txt")"; exit 1; }
    sleep 0.1
done
grep -q '^ready ' "$work/run.txt" || { echo "FAIL: run-local.sh was not ready within 30 s"; exit 1; }
# shellcheck disable=SC1091
source "$work/run/state.env"

# GET PATH from 127.0.0.1:PORT with bash's /dev/tcp (the body; the servers speak HTTP/1.1).
http_get() {
    exec 3<>"/dev/tcp/127.0.0.1/$1"
    printf 'GET %s HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n' "$2" >&3
    timeout 5 cat <&3 || true
    exec 3<&-
}

"$bin/svr-loadtest" "ws://127.0.0.1:$PORT" --dataset ct --sessions 6 --duration 8 --size 160x120 \
    --stagger 50 --session-prefix scaleout --timeout 10 --out "$work/stream.json" \
    >"$work/stream.txt" 2>&1 &
stream=$!
"$bin/svr-loadtest" "http://127.0.0.1:$PORT" --http --dataset ct --sessions 2 --duration 8 \
    --size 96x72 --out "$work/http.json" >"$work/http.txt" 2>&1 &
renders=$!
sleep 3
victim=0 most=-1
for i in "${!SERVER_PORTS[@]}"; do
    n=$(http_get "${SERVER_PORTS[$i]}" /metrics | sed -n 's/^svr_stream_sessions \([0-9]*\).*/\1/p')
    echo "server ${SERVER_NAMES[$i]} (port ${SERVER_PORTS[$i]}): ${n:-?} stream sessions"
    if [ "${n:-0}" -gt "$most" ]; then most=${n:-0}; victim=$i; fi
done
echo "kill -9 ${SERVER_NAMES[$victim]} (pid ${SERVER_PIDS[$victim]}, $most sessions)"
kill -9 "${SERVER_PIDS[$victim]}"
wait "$stream" || { echo "FAIL: the stream load test failed"; cat "$work/stream.txt"; exit 1; }
wait "$renders" || { echo "FAIL: the HTTP load test failed"; cat "$work/http.txt"; exit 1; }
cat "$work/stream.txt"

node - "$work/stream.json" "$work/http.json" "${SERVER_NAMES[$victim]}" <<'JS'
const fs = require('fs');
const [streamFile, httpFile, victim] = process.argv.slice(2);
const stream = JSON.parse(fs.readFileSync(streamFile, 'utf8'));
const http = JSON.parse(fs.readFileSync(httpFile, 'utf8'));
const problems = [];
const servers = new Set(stream.sessions.map((s) => s.servers[0]));
if (servers.size < 2) problems.push(`all 6 sessions went to one server (${[...servers]})`);
let moved = 0;
for (const s of stream.sessions) {
    const id = s.sessionId;
    if (s.errors.count !== 0) problems.push(`${id}: ${s.errors.count} errors: ${JSON.stringify(s.errors.first)}`);
    if (!s.completed) problems.push(`${id}: did not finish cleanly`);
    if (s.servers[0] === victim) {
        moved += 1;
        const r = s.reconnects[0];
        if (!r) { problems.push(`${id}: on the killed ${victim} but never reconnected`); continue; }
        if (r.server === victim) problems.push(`${id}: reconnected to the killed server`);
        if (r.finalMs === null) problems.push(`${id}: no final frame after reconnecting to ${r.server}`);
        console.log(`${id}: ${victim} -> ${r.server}: ready after ${r.readyMs.toFixed(0)} ms, ` +
                    `first frame ${r.firstFrameMs.toFixed(0)} ms, final ${r.finalMs?.toFixed(0)} ms`);
    } else if (s.reconnects.length) {
        problems.push(`${id}: on ${s.servers[0]}, which lived, yet reconnected: ${JSON.stringify(s.reconnects)}`);
    }
}
if (moved === 0) problems.push(`no session was on the killed server ${victim}`);
const statuses = http.overall.statusCounts || {};
const bad = Object.entries(statuses).filter(([code]) => code !== '200');
if (!statuses['200']) problems.push('no HTTP render succeeded');
if (bad.length) problems.push(`HTTP renders that failed: ${JSON.stringify(statuses)}`);
if (http.overall.errors.count) problems.push(`HTTP errors: ${JSON.stringify(http.overall.errors.first)}`);
console.log(`sessions per server ${JSON.stringify(stream.overall.sessionsPerServer)}; ` +
            `${moved} moved off ${victim}; HTTP statuses ${JSON.stringify(statuses)}`);
if (problems.length) { console.log('FAIL:\n  ' + problems.join('\n  ')); process.exit(1); }
JS

# TLS at nginx: the viewer over https/wss in Chromium, and an https render.
node "$root/tests/deploy/tls_viewer_check.mjs" "https://127.0.0.1:$TLS_PORT/"
echo "PASS"
