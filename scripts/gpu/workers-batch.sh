#!/bin/bash
# Issue 15 on the GPU machine, one device call (about 150 s): two render workers on one GPU
# (svr-server --gpus 0,0) against one (--gpus 0), the same svr-loadtest runs on each: 32 and 8
# stream sessions at 800x600 and HTTP renders; then sessions spread and stick on the two workers
# (/metrics per worker). Binaries from the gpu preset in .gpu with this script:
#   cmake --preset gpu && cmake --build build-gpu -j2 --target svr-server svr-preprocess svr-loadtest
#   cp build-gpu/bin/{svr-server,svr-preprocess,svr-loadtest} .gpu/ && strip .gpu/svr-*
#   cp scripts/gpu/{workers-batch,worker-metrics}.sh .gpu/        (then: bash .gpu/workers-batch.sh)
B=$(dirname "$0"); . "$B/worker-metrics.sh"; W=/tmp/wk; mkdir -p $W/data
S=$OUT/workers.txt
nvidia-smi -L | tee $S; date -u >> $S
timeout 40 $B/svr-preprocess build phantom:ct:512x512x400 -o $W/data/ct --quiet >> $S 2>&1
L="$B/svr-loadtest ws://127.0.0.1:18091 --dataset ct --session-prefix w"
for gpus in 0 0,0 0 0,0; do
    echo "== --gpus $gpus $(date +%T)" >> $S
    $B/svr-server --data $W/data --listen 127.0.0.1:18091 --backend cuda --gpus $gpus \
        --rate-limit 0 --max-sessions 128 > $W/server.log 2>&1 &
    srv=$!
    sleep 3
    head -2 $W/server.log >> $S
    tag=$(echo $gpus | tr , _)
    timeout 25 $L --sessions 32 --duration 10 --size 800x600 --out $OUT/w32-$tag.json > $W/lt.txt 2>&1
    grep -E "^overall|reconnect|error" $W/lt.txt | head -6 >> $S
    timeout 20 $L --sessions 8 --duration 8 --size 800x600 --out $OUT/w8-$tag.json > $W/lt.txt 2>&1
    grep -E "^overall|error" $W/lt.txt | head -6 >> $S
    timeout 15 $B/svr-loadtest http://127.0.0.1:18091 --http --dataset ct --sessions 8 --duration 6 \
        --size 800x600 --out $OUT/wh-$tag.json > $W/lt.txt 2>&1
    grep -E "overall|req" $W/lt.txt | head -3 >> $S
    if [ $gpus = 0,0 ]; then # 4 long sessions: spread 2/2 over the workers, and every frame stays
        timeout 15 $L --sessions 4 --duration 5 --size 400x300 --out $W/w4.json > /dev/null 2>&1 &
        lt=$!
        sleep 3
        workerMetrics 18091 >> $S
        wait $lt
    fi
    kill -TERM $srv 2>/dev/null; wait $srv
done
echo "== done $(date +%T)" >> $S
