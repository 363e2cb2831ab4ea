#!/bin/bash
# Issue 14 on the GPU machine's 16 cores: the builder at 2 and 16 threads, a baseline binary
# against the current one in the same call (alternating), then the 2048^3 CT phantom, then the
# CUDA backend against the CPU on the head CT (cuda_test). Results go to $OUT/builder.txt as
# each step ends, so a cut-off call still brings back what ran. About 450 s. Fill .gpu-q first:
#   cmake --preset gpu && cmake --build build-gpu -j2 --target svr-preprocess cuda_test
#   (the baseline: the same at the older commit, in a worktree, built with -DSVR_ENABLE_CUDA=OFF)
#   mkdir -p .gpu-q/samples && cp build-gpu/bin/{svr-preprocess,cuda_test} .gpu-q/
#   cp BASELINE/build-gpu/bin/svr-preprocess .gpu-q/svr-preprocess-base && strip .gpu-q/*
#   cp data/samples/cranium.{nhdr,raw} .gpu-q/samples/ && cp scripts/gpu/builder-batch.sh .gpu-q/
# then, carrying .gpu-q: bash .gpu-q/builder-batch.sh
set -u
B=$(dirname "$0"); W=/tmp/builder; rm -rf $W; mkdir -p $W
S=$OUT/builder.txt
nvidia-smi -L | tee $S; date -u >> $S; echo "cores $(nproc)" >> $S; cat $B/COMMIT >> $S 2>/dev/null
t() { echo "== $* $(date +%T)" >> $S; }
# build TOOL INPUT THREADS [extra...]: one fresh build, its summary line (and where the current
# binary's time went), the dataset removed.
build() {
    local tool=$1 input=$2 threads=$3 timings=; shift 3
    [ "$tool" = svr-preprocess ] && timings=--timings # the baseline may not know it
    rm -rf $W/ds
    echo "$(basename $tool) $input threads=$threads: $(timeout 300 $B/$tool build $input -o $W/ds \
        --threads $threads --quiet $timings "$@" 2>&1 | grep -E 'MB/s|rror|timings' | tr '\n' ' ')" >> $S
    rm -rf $W/ds
}
t "512x512x400, alternating base and current, 2 and 16 threads"
for round in 1 2 3; do
    for threads in 2 16; do
        build svr-preprocess-base phantom:ct:512x512x400 $threads
        build svr-preprocess phantom:ct:512x512x400 $threads
    done
done
t "2048^3, current, 16 threads"
build svr-preprocess phantom:ct:2048x2048x2048 16 --memory-limit 16384
t cuda_test
SVR_SAMPLE_CT=$B/samples/cranium.nhdr SVR_PROGRESS=0 timeout 90 $B/cuda_test > $OUT/cuda_test.txt 2>&1
tail -3 $OUT/cuda_test.txt >> $S
grep -h -E "FAILED|Failure" $OUT/cuda_test.txt | head -10 >> $S
t "1024^3, base and current, 16 threads; current, 2 threads"
build svr-preprocess-base phantom:ct:1024x1024x1024 16
build svr-preprocess phantom:ct:1024x1024x1024 16
build svr-preprocess phantom:ct:1024x1024x1024 2
t "2048^3, base, 16 threads"
build svr-preprocess-base phantom:ct:2048x2048x2048 16 --memory-limit 16384
t done
