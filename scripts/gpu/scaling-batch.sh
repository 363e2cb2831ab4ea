#!/bin/bash
# Issue 16 on a machine with several GPUs (nvidia-h100-x2 or larger), server and harness both
# there over loopback. One device call per dataset and size, each about 300 s (the 2048^3
# phantom's build, about 170 s on 16 cores, once per machine: the calls after the first, made
# while it is warm, reuse it):
#   bash .gpu/scaling-batch.sh ct              the 512x512x400 CT phantom, both sizes
#   bash .gpu/scaling-batch.sh big 800x600     a 2048^3 CT phantom, so that bricks are shared
#   bash .gpu/scaling-batch.sh big 1920x1080   and evicted, one size per call
# For each size (800x600 and 1920x1080 unless one is given) and placement (--gpus 0, then every
# GPU), svr-loadtest --sweep 8,16,32,64 (10 s each, sessions 50 ms apart); each sweep prints its
# capacity (the most sessions each holding >= 30 interactive fps with p99 <= 33 ms, no errors).
# The summary ends with the capacity per placement and its ratio to N x one GPU's (the aim is
# >= 0.9), then the per-worker balance of a 64-session run at 800x600 (/metrics). Binaries from
# the gpu preset in .gpu with this script:
#   cmake --preset gpu && cmake --build build-gpu -j2 --target svr-server svr-preprocess svr-loadtest
#   cp build-gpu/bin/{svr-server,svr-preprocess,svr-loadtest} .gpu/ && strip .gpu/svr-*
#   cp scripts/gpu/{scaling-batch,worker-metrics}.sh .gpu/   (then, carrying .gpu, the calls above)
set -u
B=$(dirname "$0"); . "$B/worker-metrics.sh"; W=/tmp/scaling; mkdir -p $W/data
which=${1:-ct}
sizes=${2:-800x600 1920x1080}
S=$OUT/scaling-$which.txt
nvidia-smi -L | tee $S; date -u >> $S
n=$(nvidia-smi -L | grep -c '^GPU')
all=$(seq -s, 0 $((n - 1)))
placements="0"
[ "$n" -gt 1 ] && placements="0 $all"
if [ ! -f $W/data/$which/bricks.db ]; then
    case $which in
        ct) timeout 60 $B/svr-preprocess build phantom:ct:512x512x400 -o $W/data/$which --quiet >> $S 2>&1 ;;
        big) timeout 280 $B/svr-preprocess build phantom:ct:2048x2048x2048 -o $W/data/$which \
                 --memory-limit 16384 >> $S 2>&1 ;;
        *) echo "scaling-batch: give ct or big" >&2; exit 2 ;;
    esac
fi
capacity=$W/capacity-$which.txt
rm -f $capacity
port=18095
for size in $sizes; do
    for gpus in $placements; do
        echo "== $which $size --gpus $gpus $(date +%T)" >> $S
        $B/svr-server --data $W/data --listen 127.0.0.1:$port --backend cuda --gpus $gpus \
            --rate-limit 0 --max-sessions 256 > $W/server.log 2>&1 &
        srv=$!
        sleep 3
        tag=$which-$size-$(echo $gpus | tr , _)
        # Sessions 50 ms apart (64 start within 3.2 s), so that they overlap for most of the 10 s.
        timeout 110 $B/svr-loadtest ws://127.0.0.1:$port --dataset $which --sweep 8,16,32,64 \
            --duration 10 --stagger 50 --size $size --session-prefix s --out $OUT/sweep-$tag.json > $W/lt.txt 2>&1
        grep -v "^sweep:" $W/lt.txt | tail -7 >> $S
        echo "$size gpus=$gpus $(sed -n 's/^capacity: \([0-9]*+\{0,1\}\).*/\1/p' $W/lt.txt)" >> $capacity
        if [ "$gpus" = "$all" ] && [ "$size" = 800x600 ]; then # the balance over the workers
            timeout 30 $B/svr-loadtest ws://127.0.0.1:$port --dataset $which --sessions 64 --duration 10 \
                --stagger 50 --size $size --session-prefix b --out $W/balance.json > /dev/null 2>&1 &
            lt=$!
            sleep 8 # every session started (3.2 s) and past its warm-up
            workerMetrics $port >> $S
            wait $lt
        fi
        kill -TERM $srv 2>/dev/null; wait $srv
    done
done
echo "== capacity (sessions at >= 30 fps, p99 <= 33 ms) and the ratio to $n x one GPU's" >> $S
for size in $sizes; do
    one=$(awk -v s=$size '$1 == s && $2 == "gpus=0" {print $3}' $capacity)
    every=$(awk -v s=$size -v g="gpus=$all" '$1 == s && $2 == g {print $3}' $capacity | tail -1)
    # "64+": the sweep's top count passed, so the capacity is at least that (sweep further).
    awk -v s=$size -v one="${one:-0}" -v every="${every:-0}" -v n=$n -v w=$which 'BEGIN {
        printf "%s %s: 1 GPU %s, %d GPUs %s, ratio %.2f of %d x one%s\n", w, s, one, n, every,
               (one + 0 > 0 ? (every + 0) / (n * (one + 0)) : 0), n,
               (index(one every, "+") ? " (a count marked + is a lower bound)" : "") }' >> $S
done
echo "== done $(date +%T)" >> $S
