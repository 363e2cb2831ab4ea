#!/usr/bin/env bash
# Builds the libFuzzer targets (build-fuzz: clang-14, ASan + UBSan with float-cast-overflow)
# and runs each on its corpus (tests/fuzz/corpus/<target>, copied: the repository's corpus is
# only changed by --merge) for --seconds, two targets at a time, then prints one row per target:
# seconds, executions, executions/s, corpus size, and what it found. A crash, a leak, a
# sanitizer report or a timeout writes the input to build-fuzz/artifacts/ and fails the run.
#   tests/fuzz/run.sh [--seconds 30] [--runs N] [--targets fuzz_a,fuzz_b] [--parallel 2]
#                     [--jobs N] [--merge] [--seeds]
# --runs N stops a target after N executions (or --seconds, whichever comes first).
# --jobs N runs N fuzzing processes per target (libFuzzer -fork; the long run on many cores),
# --merge adds the new inputs that widen coverage to tests/fuzz/corpus, --seeds rewrites the
# binary seeds (tests/fuzz/make_seeds.cpp). The HTTP target serves a phantom dataset made with
# build/bin/svr-preprocess when that exists (scripts/build.sh), else no dataset.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../.." && pwd)
seconds=30 parallel=2 jobs=1 merge="" seeds="" targets="" runs=-1
all=(fuzz_nrrd_header fuzz_nifti_header fuzz_view_json fuzz_http_request fuzz_websocket_server
     fuzz_brick_decoder fuzz_dataset_metadata)
while [ $# -gt 0 ]; do
    case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    --targets) targets=$2; shift 2 ;;
    --parallel) parallel=$2; shift 2 ;;
    --jobs) jobs=$2; shift 2 ;;
    --runs) runs=$2; shift 2 ;;
    --merge) merge=1; shift ;;
    --seeds) seeds=1; shift ;;
    -h | --help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "fuzz: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
if [ -n "$targets" ]; then IFS=, read -r -a run <<<"$targets"; else run=("${all[@]}"); fi
for t in "${run[@]}"; do
    [[ " ${all[*]} " == *" $t "* ]] || { echo "fuzz: no target '$t' (${all[*]})" >&2; exit 2; }
done
command -v clang++-14 >/dev/null ||
    { echo "fuzz: clang++-14 is missing: apt-get install clang-14 libclang-rt-14-dev (scripts/install-deps.sh test)" >&2; exit 1; }

build="$root/build-fuzz"
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$build" -DSVR_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo \
        -DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14 -DSVR_BUILD_BENCH=OFF >/dev/null
fi
cmake --build "$build" -j"$(nproc)" --target "${run[@]}" make_seeds
if [ -n "$seeds" ]; then "$build/bin/make_seeds" "$here/corpus"; fi

work=$(mktemp -d /tmp/svr-fuzz.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$build/artifacts" "$work/data"
if [ -x "$root/build/bin/svr-preprocess" ]; then
    "$root/build/bin/svr-preprocess" build phantom:ct:48x40x32 -o "$work/data/ct" --quiet >/dev/null
fi
export SVR_FUZZ_DATA="$work/data" SVR_FUZZ_WEB="$root/web" SVR_PROGRESS=0
# Leaks are findings; UBSan stops at its first report (-fno-sanitize-recover in the build).
# Berkeley DB's memory is suppressed: its private environment links its allocations by offsets
# inside the region, which LeakSanitizer cannot follow, so a store still open reads as a leak
# (tests/support/lsan.supp).
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0" UBSAN_OPTIONS="print_stacktrace=1"
export LSAN_OPTIONS="suppressions=$root/tests/support/lsan.supp"

one() { # target
    local t=$1 corpus="$work/corpus/$1" log="$work/$1.log"
    mkdir -p "$corpus"
    cp -r "$here/corpus/$t/." "$corpus/" 2>/dev/null || true
    local fork=()
    [ "$jobs" -gt 1 ] && fork=(-fork="$jobs" -ignore_crashes=0)
    set +e
    "$build/bin/$t" "$corpus" -max_total_time="$seconds" -runs="$runs" -timeout=20 -rss_limit_mb=2048 \
        -print_final_stats=1 -artifact_prefix="$build/artifacts/$t-" "${fork[@]}" >"$log" 2>&1
    echo $? >"$work/$t.rc"
    set -e
    if [ -n "$merge" ]; then
        "$build/bin/$t" -merge=1 "$here/corpus/$t" "$corpus" >>"$log" 2>&1 || true
    fi
}
pids=()
for t in "${run[@]}"; do
    one "$t" &
    pids+=($!)
    if [ ${#pids[@]} -ge "$parallel" ]; then wait "${pids[0]}"; pids=("${pids[@]:1}"); fi
done
wait

failed=0
printf '\n| target | seconds | executions | exec/s | corpus | result |\n| --- | --- | --- | --- | --- | --- |\n'
for t in "${run[@]}"; do
    log="$work/$t.log" rc=$(cat "$work/$t.rc" 2>/dev/null || echo 1) # no rc: the run itself was killed
    # A run that printed no stats (killed, or dead before its first input) counts as failed.
    execs=$( (grep -o 'stat::number_of_executed_units: [0-9]*' "$log" || true) | awk '{s += $2} END {print s + 0}')
    took=$( (grep -o 'Done [0-9]* runs in [0-9]* second' "$log" || true) | awk '{print $5}' | tail -1)
    [ "$execs" -gt 0 ] || rc=${rc/#0/1}
    [ -n "$took" ] && [ "$took" -gt 0 ] || took=$seconds
    rate=$((execs / took))
    size=$(find "$work/corpus/$t" -type f | wc -l)
    result="ok"
    if [ "$rc" -ne 0 ]; then
        failed=1
        why=$( (grep -m1 -E 'ERROR: |runtime error|SUMMARY' "$log" || tail -n 1 "$log") | cut -c1-120)
        result="FOUND: $why (log and any input in build-fuzz/artifacts/)"
        cp "$log" "$build/artifacts/$t.log"
    fi
    printf '| %s | %s | %s | %s | %s | %s |\n' "$t" "$took" "$execs" "$rate" "$size" "$result"
done
if [ $failed -ne 0 ]; then
    echo "fuzz: a target found a problem; its log and input are in $build/artifacts/ (reproduce: build-fuzz/bin/TARGET INPUT)" >&2
    exit 1
fi
