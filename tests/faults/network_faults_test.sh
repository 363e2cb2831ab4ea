#!/usr/bin/env bash
# Hostile clients against the real svr-server on loopback (CPU backend), each bounded in count
# and time, with Debian's slowhttptest and wrk:
#   slowloris (headers sent a line at a time), slow body, a client that never reads its
#   answers (slow read), 10,000 connections opened and dropped, oversized headers and URLs, and
#   a wrk flood of /healthz and of the dataset list.
# During each attack a probe must keep getting /healthz within 2 s, and after it the server must
# be alive, answer, and hold no more file descriptors than before (within a small margin).
# Prints one line per attack (what ran, its count, the probes answered, fds before and after).
# Usage: network_faults_test.sh BIN_DIR   (exit 77: slowhttptest or wrk missing)
set -euo pipefail
bin=$(cd "${1:?usage: network_faults_test.sh BIN_DIR}" && pwd)
skip() { echo "SKIP: $*"; exit 77; }
command -v slowhttptest >/dev/null || skip "slowhttptest is missing (scripts/install-deps.sh test installs it)"
command -v wrk >/dev/null || skip "wrk is missing (scripts/install-deps.sh test installs it)"
work=$(mktemp -d /tmp/svr-netfaults.XXXXXX)
server=""
cleanup() {
    local rc=$?
    [ -n "$server" ] && kill -TERM "$server" 2>/dev/null && wait "$server" 2>/dev/null || true
    [ $rc -ne 0 ] && [ $rc -ne 77 ] && tail -5 "$work/server.log" 2>/dev/null
    rm -rf "$work"
    exit $rc
}
trap cleanup EXIT
"$bin/svr-preprocess" build phantom:ct:48x40x32 -o "$work/data/ct" --quiet >/dev/null
# shellcheck source=../../scripts/lib/server.sh
source "$(dirname "$0")/../../scripts/lib/server.sh"
start_server "$bin" "$work/server.out" "$work/server.log" --data "$work/data" \
    --listen 127.0.0.1:0 --backend cpu --rate-limit 0 --max-connections 1024 || { echo "FAIL"; exit 1; }
server=$server_pid port=$server_port
url="http://127.0.0.1:$port"
fds() { ls "/proc/$server/fd" | wc -l; }
# One GET with a 2 s limit: the status code, or 000.
probe() { curl -s -o /dev/null -m 2 -w '%{http_code}' "$url$1" || true; }
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
# Runs "$@" in the background while probing /healthz every 0.5 s; checks the probes and fds.
under_attack() {
    local name=$1; shift
    local before ok=0 bad=0 code
    before=$(fds)
    "$@" >"$work/attack.log" 2>&1 &
    local attack=$!
    while kill -0 "$attack" 2>/dev/null; do
        code=$(probe /healthz)
        if [ "$code" = 200 ]; then ok=$((ok + 1)); else bad=$((bad + 1)); fi
        sleep 0.5
    done
    wait "$attack" || true
    kill -0 "$server" 2>/dev/null || { fail "$name: the server died"; return; }
    # Connections the attack left are closed by the server's timeouts (30 s read, 10 s write).
    local after=0
    for _ in $(seq 1 80); do
        after=$(fds)
        [ "$after" -le $((before + 4)) ] && break
        sleep 0.5
    done
    echo "$name: probes $ok answered, $bad not; fds $before before, $after after"
    [ "$bad" -eq 0 ] || fail "$name: $bad health probes went unanswered within 2 s"
    [ "$ok" -gt 0 ] || fail "$name: no probe ran"
    [ "$after" -le $((before + 4)) ] || fail "$name: $((after - before)) file descriptors more than before"
    [ "$(probe /api/v1/datasets)" = 200 ] || fail "$name: the server does not answer afterwards"
}

under_attack "slowloris: 300 connections, a header line every 2 s, 12 s" \
    slowhttptest -H -c 300 -r 150 -i 2 -l 12 -u "$url/healthz" -p 2 -x 24
under_attack "slow body: 300 POSTs of 8 KB declared, sent 24 bytes every 2 s, 12 s" \
    slowhttptest -B -c 300 -r 150 -i 2 -l 12 -s 8192 -u "$url/api/v1/render" -p 2 -x 24
under_attack "slow read: 200 clients reading 32 bytes every 3 s of the dataset description, 12 s" \
    slowhttptest -X -c 200 -r 100 -l 12 -w 32 -y 64 -n 3 -z 32 -k 10 -u "$url/api/v1/datasets/ct" -p 2
drop_connections() {
    local n
    for n in $(seq 1 10000); do
        exec 3<>"/dev/tcp/127.0.0.1/$port" || continue
        exec 3<&-
    done
}
under_attack "10,000 connections opened and dropped" drop_connections
# Limits answered with their own status.
big_header=$(head -c 20000 /dev/zero | tr '\0' a)
code=$(curl -s -o /dev/null -m 5 -w '%{http_code}' -H "X-Big: $big_header" "$url/healthz" || true)
[ "$code" = 431 ] && echo "oversized header (20 KB): 431" || fail "a 20 KB header got $code, not 431"
long_path=$(head -c 9000 /dev/zero | tr '\0' a)
code=$(curl -s -o /dev/null -m 5 -w '%{http_code}' "$url/$long_path" || true)
[ "$code" = 414 ] && echo "oversized URL (9 KB): 414" || fail "a 9 KB URL got $code, not 414"
code=$(head -c 2000000 /dev/zero | curl -s -o /dev/null -m 5 -w '%{http_code}' -X POST --data-binary @- "$url/api/v1/render" || true)
[ "$code" = 413 ] && echo "oversized body (2 MB): 413" || fail "a 2 MB body got $code, not 413"
under_attack "wrk: 64 connections on /healthz, 5 s" wrk -t 2 -c 64 -d 5s "$url/healthz"
grep -E "Requests/sec|Non-2xx|Socket errors|requests in" "$work/attack.log" | sed 's/^/  /'
under_attack "wrk: 256 connections on /api/v1/datasets, 5 s" wrk -t 2 -c 256 -d 5s "$url/api/v1/datasets"
grep -E "Requests/sec|Non-2xx|Socket errors|requests in" "$work/attack.log" | sed 's/^/  /'
if grep -q "Non-2xx" "$work/attack.log"; then fail "wrk saw answers that were not 2xx"; fi
kill -TERM "$server"
code=0
wait "$server" || code=$?
server=""
[ "$code" -eq 0 ] || fail "svr-server exited $code on SIGTERM after the attacks"
[ "$failures" -eq 0 ] || exit 1
echo "PASS"
