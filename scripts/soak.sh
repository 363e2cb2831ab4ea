#!/usr/bin/env bash
# The soak (issue 17; a script, not CI): N stream sessions on one svr-server for M minutes
# (svr-loadtest runs back to back, each at most 10 min), the server's RSS, open file
# descriptors, threads and (on the GPU) device memory sampled every 10 s into soak.csv, then a
# verdict: RSS and device memory flat over the second half (a least-squares slope under
# --max-growth MB per hour), no more fds or threads at the end than after the first minute (a
# quarter of a shorter run), and no error in any run.
#   scripts/soak.sh [--sessions 4] [--minutes 20] [--backend cpu|cuda] [--size 256x256]
#                   [--dataset phantom:ct:256x256x200 | DIR] [--out DIR] [--bin DIR]
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
sessions=4 minutes=20 backend=cpu size=256x256 dataset=phantom:ct:256x256x200 out="" bin="$root/build/bin"
max_growth=20
while [ $# -gt 0 ]; do
    case "$1" in
    --sessions) sessions=$2; shift 2 ;;
    --minutes) minutes=$2; shift 2 ;;
    --backend) backend=$2; shift 2 ;;
    --size) size=$2; shift 2 ;;
    --dataset) dataset=$2; shift 2 ;;
    --out) out=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --max-growth) max_growth=$2; shift 2 ;;
    -h | --help) sed -n '2,10p' "$0"; exit 0 ;;
    *) echo "soak: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
[ -n "$out" ] || out=$(mktemp -d /tmp/svr-soak.XXXXXX)
mkdir -p "$out/data"
if [ -d "$dataset" ]; then
    ln -sfn "$(cd "$dataset" && pwd)" "$out/data/soak"
else
    "$bin/svr-preprocess" build "$dataset" -o "$out/data/soak" --quiet --overwrite >/dev/null
fi
# shellcheck source=lib/server.sh
source "$root/scripts/lib/server.sh"
sampler=""
start_server "$bin" "$out/server.out" "$out/server.log" --data "$out/data" --listen 127.0.0.1:0 \
    --backend "$backend" --rate-limit 0 || exit 1
server=$server_pid port=$server_port
trap 'kill -TERM $server 2>/dev/null; wait $server 2>/dev/null || true; [ -n "$sampler" ] && kill $sampler 2>/dev/null || true' EXIT
gpu_mem() {
    command -v nvidia-smi >/dev/null || { echo 0; return; }
    nvidia-smi --query-compute-apps=pid,used_memory --format=csv,noheader,nounits 2>/dev/null |
        awk -F', ' -v p="$server" '$1 == p {print $2; found = 1} END {if (!found) print 0}'
}
echo "seconds,rss_mb,fds,threads,gpu_mb" >"$out/soak.csv"
start=$(date +%s)
(
    while kill -0 "$server" 2>/dev/null; do
        rss=$(awk '/VmRSS/ {print $2 / 1024}' "/proc/$server/status")
        threads=$(awk '/Threads/ {print $2}' "/proc/$server/status")
        echo "$(( $(date +%s) - start )),$rss,$(ls "/proc/$server/fd" | wc -l),$threads,$(gpu_mem)" >>"$out/soak.csv"
        sleep 10
    done
) &
sampler=$!
total=$((minutes * 60)) run=0 errors=0
echo "soak: $sessions sessions at $size for $minutes min on $backend (server pid $server); samples in $out/soak.csv"
while [ $(( $(date +%s) - start )) -lt "$total" ]; do
    left=$(( total - ($(date +%s) - start) ))
    d=$(( left < 600 ? left : 600 ))
    [ "$d" -lt 5 ] && break
    run=$((run + 1))
    "$bin/svr-loadtest" "ws://127.0.0.1:$port" --dataset soak --sessions "$sessions" --duration "$d" \
        --size "$size" --out "$out/run-$run.json" --quiet >"$out/run-$run.txt" 2>&1 || true
    summary=$(node -e "const o = require('$out/run-$run.json').overall;
        console.log(o.errors.count + ' ' + o.frames.total + ' frames, ' + o.fpsInteractive.toFixed(1) +
                    ' interactive frames/s a session, latency p50 ' + o.latencyMs.p50.toFixed(1) + ' ms, ' +
                    o.sessionsCompleted + ' of ' + o.sessions + ' sessions completed')" 2>/dev/null ||
        echo "1 no report (see $out/run-$run.txt)")
    errors=$((errors + ${summary%% *}))
    echo "soak: run $run ($d s): ${summary#* }, errors ${summary%% *}"
done
kill "$sampler" 2>/dev/null || true
wait "$sampler" 2>/dev/null || true
kill -0 "$server" 2>/dev/null || { echo "soak: FAIL: the server died ($(tail -2 "$out/server.log"))"; exit 1; }
# The verdict from the samples: slopes over the second half, fds and threads after the first minute.
awk -F, -v growth="$max_growth" -v errors="$errors" '
    BEGIN { n = 0 }
    NR == 1 { next }
    { t[n] = $1; rss[n] = $2; fds[n] = $3; thr[n] = $4; gpu[n] = $5; n++ }
    END {
        if (n < 4) { print "soak: FAIL: too few samples (" n ")"; exit 1 }
        h = int(n / 2); m = n - h
        for (k = 0; k < 2; k++) {
            sx = sy = sxx = sxy = 0
            for (i = h; i < n; i++) { x = t[i] / 3600; y = (k ? gpu[i] : rss[i]); sx += x; sy += y; sxx += x * x; sxy += x * y }
            slope[k] = (m * sxy - sx * sy) / (m * sxx - sx * sx)
        }
        # The reference: after the first minute (a quarter of a shorter run), sessions warm.
        ref = t[n-1] / 4 < 60 ? t[n-1] / 4 : 60
        first = 0; for (i = 0; i < n; i++) if (t[i] >= ref) { first = i; break }
        maxr = 0; for (i = 0; i < n; i++) if (rss[i] > maxr) maxr = rss[i]
        printf "soak: %d samples over %d s: RSS %.1f MB at start, %.1f after the first minute, %.1f at the end (max %.1f), second-half slope %+.1f MB/h; " \
               "GPU %.0f -> %.0f MB (slope %+.1f MB/h); fds %d -> %d; threads %d -> %d; errors %d\n",
               n, t[n-1], rss[0], rss[first], rss[n-1], maxr, slope[0], gpu[0], gpu[n-1], slope[1], fds[first], fds[n-1], thr[first], thr[n-1], errors
        bad = 0
        if (slope[0] > growth) { print "soak: FAIL: RSS grows " slope[0] " MB/h"; bad = 1 }
        if (slope[1] > growth) { print "soak: FAIL: GPU memory grows " slope[1] " MB/h"; bad = 1 }
        if (fds[n-1] > fds[first] + 2) { print "soak: FAIL: file descriptors grew"; bad = 1 }
        if (thr[n-1] > thr[first] + 2) { print "soak: FAIL: threads grew"; bad = 1 }
        if (errors > 0) { print "soak: FAIL: " errors " errors in the load test"; bad = 1 }
        exit bad
    }' "$out/soak.csv"
