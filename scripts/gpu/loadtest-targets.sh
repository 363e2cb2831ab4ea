# Sourced by the device batches: loadtestTargets B W SECONDS runs issue 12's load-test targets
# against an svr-server on 127.0.0.1:18090 serving W/data (one session at 1920x1080 JPEG q80,
# 8 and 32 sessions at 800x600, SECONDS each) and appends what svr-loadtest prints to
# $OUT/loadtest.txt; the server stays up for the caller's further runs (loadtestServerStop W).
# The backend is CUDA; SVR_BACKEND=cpu tries the script on a machine without a GPU.
loadtestTargets() {
    local B=$1 W=$2 s=$3
    $B/svr-server --data $W/data --listen 127.0.0.1:18090 --backend ${SVR_BACKEND:-cuda} --rate-limit 0 \
        --max-sessions 128 > $W/server.log 2>&1 &
    LOADTEST_SERVER=$!
    sleep 3
    L="$B/svr-loadtest ws://127.0.0.1:18090 --dataset ct"
    timeout $((s + 20)) $L --sessions 1 --duration $s --size 1920x1080 \
        --settings '{"qualityInteractive": 80}' --out $W/lt1.json >> $OUT/loadtest.txt 2>&1
    timeout $((s + 20)) $L --sessions 8 --duration $s --size 800x600 --out $W/lt8.json >> $OUT/loadtest.txt 2>&1
    timeout $((s + 20)) $L --sessions 32 --duration $s --size 800x600 --out $W/lt32.json >> $OUT/loadtest.txt 2>&1
}

loadtestServerStop() {
    kill -TERM $LOADTEST_SERVER; wait $LOADTEST_SERVER; tail -3 $1/server.log >> $OUT/loadtest.txt
}
