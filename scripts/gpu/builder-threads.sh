#!/bin/bash
# Where a build's CPU goes, per thread: runs `svr-preprocess build INPUT --threads N --timings`
# and samples /proc/PID/task/*/stat every half second, then prints the CPU seconds of each
# thread name (svr-pool workers, the svr-rows writer, svr-trickle, the main thread as
# svr-preprocess; threads that ended before the last sample, like the per-slab svr-reader
# threads, are counted in "ended") against the wall time: idle cores show as a low total.
# Usage: builder-threads.sh SVR_PREPROCESS INPUT THREADS [build options...]
set -u
tool=$1 input=$2 threads=$3; shift 3
out=/tmp/builder-threads.$$; rm -rf $out.ds
tick=$(getconf CLK_TCK)
start=$(date +%s.%N)
$tool build $input -o $out.ds --threads $threads --quiet --timings "$@" > $out.log 2>&1 &
pid=$!
declare -A cpu name
while kill -0 $pid 2>/dev/null; do
    for stat in /proc/$pid/task/*/stat; do
        read -r line < $stat 2>/dev/null || continue
        tid=${stat#/proc/$pid/task/}; tid=${tid%/stat}
        rest=${line#*) }; fields=($rest)
        cpu[$tid]=$(( ${fields[11]} + ${fields[12]} ))  # utime + stime, in ticks
        name[$tid]=$(cat /proc/$pid/task/$tid/comm 2>/dev/null || echo "?")
    done
    read -r line < /proc/$pid/stat 2>/dev/null && { rest=${line#*) }; f=($rest); total=$(( ${f[11]} + ${f[12]} )); }
    sleep 0.5
done
wait $pid; rc=$?
wall=$(awk -v a=$start -v b=$(date +%s.%N) 'BEGIN { printf "%.2f", b - a }')
sec() { awk -v t=$1 -v k=$tick 'BEGIN { printf "%.2f", t / k }'; }
cat $out.log
declare -A byName
seen=0
for tid in "${!cpu[@]}"; do byName[${name[$tid]}]=$(( ${byName[${name[$tid]}]:-0} + ${cpu[$tid]} )); seen=$(( seen + cpu[$tid] )); done
echo "cpu seconds by thread (wall $wall s, $threads threads, rc $rc):"
for n in "${!byName[@]}"; do echo "  $n $(sec ${byName[$n]})"; done
echo "  ended $(sec $(( ${total:-0} - seen )))"
echo "  process (to the last sample) $(sec ${total:-0}), cores busy on average $(awk -v t=${total:-0} -v k=$tick -v w=$wall 'BEGIN { printf "%.2f", t / k / w }')"
rm -rf $out.ds $out.log
