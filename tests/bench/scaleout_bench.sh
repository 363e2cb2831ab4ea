#!/usr/bin/env bash
# Behind nginx against direct (issue 15): svr-loadtest's stream sessions and HTTP renders on
# one svr-server directly, then through nginx (docker/run-local.sh) to 1, 2 and 3 servers, on
# this machine's cores (CPU backend, loopback). Prints one table: per-session interactive
# frames/s, the servers' output (frames/s all sessions together), input-to-frame latency p50
# and p99, HTTP renders/s and their latency p50/p99; then what nginx adds: the differences of
# the HTTP latency through nginx to 1 server against direct (the same server, the same work).
# The direct run is repeated last, so the table shows how much the machine drifted meanwhile.
#   tests/bench/scaleout_bench.sh [BIN_DIR] [--sessions 6] [--duration 8] [--size 256x256]
#                                 [--http-clients 2] [--http-size 32x32]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin"
if [ $# -gt 0 ] && [ "${1#--}" = "$1" ]; then bin=$(cd "$1" && pwd); shift; fi
sessions=6 duration=8 size=256x256 clients=2 http_size=32x32
while [ $# -gt 0 ]; do
    case "$1" in
    --sessions) sessions=$2; shift 2 ;;
    --duration) duration=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --http-clients) clients=$2; shift 2 ;;
    --http-size) http_size=$2; shift 2 ;;
    *) echo "scaleout_bench: unknown option '$1'" >&2; exit 2 ;;
    esac
done
work=$(mktemp -d /tmp/svr-scaleout-bench.XXXXXX)
runner=""
cleanup() {
    [ -n "$runner" ] && kill -TERM "$runner" 2>/dev/null && wait "$runner" 2>/dev/null || true
    rm -rf "$work"
}
trap cleanup EXIT
server_args=(--backend cpu --rate-limit 0)
"$bin/svr-preprocess" build phantom:ct:128x128x96 -o "$work/data/ct" --quiet >/dev/null

# One measurement against ws/http://127.0.0.1:$1: the stream run, then the HTTP run.
measure() {
    local port=$1 tag=$2
    "$bin/svr-loadtest" "ws://127.0.0.1:$port" --dataset ct --sessions "$sessions" \
        --duration "$duration" --size "$size" --stagger 100 --session-prefix bench \
        --out "$work/$tag-stream.json" --quiet >/dev/null
    "$bin/svr-loadtest" "http://127.0.0.1:$port" --http --dataset ct --sessions "$clients" \
        --duration "$duration" --size "$http_size" --out "$work/$tag-http.json" --quiet >/dev/null
}

start_nginx() { # $1 servers
    local n=$1
    "$root/docker/run-local.sh" --data "$work/data" --servers "$n" --port 0 --tls-port 0 \
        --server-port 0 --work "$work/run-$n" --bin "$bin" -- "${server_args[@]}" \
        >"$work/run-$n.txt" 2>&1 &
    runner=$!
    for _ in $(seq 1 300); do
        grep -q '^ready ' "$work/run-$n.txt" 2>/dev/null && return 0
        sleep 0.1
    done
    echo "scaleout_bench: run-local.sh did not start: $(tail -3 "$work/run-$n.txt")" >&2
    exit 1
}
stop_nginx() {
    kill -TERM "$runner" 2>/dev/null || true
    wait "$runner" 2>/dev/null || true
    runner=""
}

echo "scaleout_bench: $sessions stream sessions at $size and $clients HTTP clients ($http_size JPEG)," \
     "${duration} s each, CPU backend, $(nproc) cores, phantom ct 128x128x96"
# Direct: one server, no proxy.
# shellcheck source=../../scripts/lib/server.sh
source "$root/scripts/lib/server.sh"
measure_direct() {
    start_server "$bin" "$work/$1.out" "$work/$1.log" --data "$work/data" --listen 127.0.0.1:0 \
        "${server_args[@]}" || exit 1
    measure "$server_port" "$1"
    kill -TERM "$server_pid"; wait "$server_pid" || true
}
measure_direct direct
for n in 1 2 3; do
    start_nginx "$n"
    # shellcheck disable=SC1090
    source "$work/run-$n/state.env"
    measure "$PORT" "nginx$n"
    stop_nginx
done
measure_direct direct2

node - "$work" <<'JS'
const fs = require('fs');
const dir = process.argv[2];
const read = (f) => JSON.parse(fs.readFileSync(`${dir}/${f}`, 'utf8'));
const rows = [['direct', 'direct, 1 server'], ['nginx1', 'nginx, 1 server'], ['nginx2', 'nginx, 2 servers'], ['nginx3', 'nginx, 3 servers'], ['direct2', 'direct, 1 server (again)']];
const f = (v, d = 1) => (v === null || v === undefined ? '-' : Number(v).toFixed(d));
console.log('\n| setup | int. fps / session | frames/s (all) | stream p50 ms | stream p99 ms | final p50 ms | spread | renders/s | render p50 ms | render p99 ms | errors |');
console.log('| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |');
const base = {};
for (const [tag, name] of rows) {
    const s = read(`${tag}-stream.json`).overall, h = read(`${tag}-http.json`).overall;
    const spread = Object.values(s.sessionsPerServer || {}).join('/');
    console.log(`| ${name} | ${f(s.fpsInteractive)} | ${f(s.fpsAggregate)} | ${f(s.latencyMs.p50)} | ${f(s.latencyMs.p99)} | ${f(s.timeToFinalMs.p50, 0)} | ${spread} | ${f(h.requestsPerSecond)} | ${f(h.latencyMs.p50, 2)} | ${f(h.latencyMs.p99, 2)} | ${s.errors.count + h.errors.count} |`);
    base[tag] = { s, h };
}
// The direct baseline: the mean of the runs before and after.
const mean = (a, b) => (a + b) / 2;
const d = { p50: mean(base.direct.h.latencyMs.p50, base.direct2.h.latencyMs.p50), p99: mean(base.direct.h.latencyMs.p99, base.direct2.h.latencyMs.p99) };
const n = base.nginx1.h.latencyMs;
const dStream = mean(base.direct.s.latencyMs.p50, base.direct2.s.latencyMs.p50);
console.log(`\nnginx adds to an HTTP render (1 server, same load): p50 ${f(n.p50 - d.p50, 2)} ms, p99 ${f(n.p99 - d.p99, 2)} ms` +
            ` (direct p50 ${f(d.p50, 2)} / p99 ${f(d.p99, 2)} ms); to a stream frame p50 ${f(base.nginx1.s.latencyMs.p50 - dStream, 1)} ms`);
console.log(`aggregate frames/s, 3 servers over 1 (through nginx): ${f(base.nginx3.s.fpsAggregate / base.nginx1.s.fpsAggregate, 2)}x on ${require('os').cpus().length} cores`);
JS
