#!/bin/bash
# The CUDA backend against the CPU after a change to the shared ray-casting core: cuda_test (the
# same pictures within 2/255, the sample CT included), the stability cases on CUDA, and
# gpu_render_bench for a baseline binary and the current one in the same call (alternating). About
# 200 s. Results in $OUT/agreement.txt as each step ends. Fill .gpu-q first (gpu preset):
#   cmake --build build-gpu -j2 --target cuda_test stability_test gpu_render_bench
#   cp build-gpu/bin/{cuda_test,stability_test,gpu_render_bench} .gpu-q/
#   cp BASELINE/bin/gpu_render_bench .gpu-q/gpu_render_bench-base && strip .gpu-q/*
#   cp data/samples/cranium.{nhdr,raw} .gpu-q/samples/ && cp scripts/gpu/agreement-batch.sh .gpu-q/
# then, carrying .gpu-q: bash .gpu-q/agreement-batch.sh
set -u
B=$(dirname "$0"); W=/tmp/agreement; rm -rf $W; mkdir -p $W
S=$OUT/agreement.txt
nvidia-smi -L | tee -a $S; date -u >> $S; cat $B/COMMIT >> $S 2>/dev/null
t() { echo "== $* $(date +%T)" >> $S; }
t cuda_test
SVR_AGREEMENT_IMAGES=$W/images SVR_SAMPLE_CT=$B/samples/cranium.nhdr SVR_PROGRESS=0 timeout 120 \
    $B/cuda_test > $OUT/cuda_test.txt 2>&1
grep -E "^(ct|labels|sheets|cranium) " $OUT/cuda_test.txt | awk '{print "  " $0}' >> $S
tail -3 $OUT/cuda_test.txt >> $S
grep -h -E "FAILED|Failure|worst at" $OUT/cuda_test.txt | head -10 >> $S
[ -d $W/images ] && tar -cf $OUT/agreement-images.tar -C $W images
t stability_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 120 $B/stability_test > $OUT/stability.txt 2>&1
tail -3 $OUT/stability.txt >> $S
grep -h -E "FAILED|Failure" $OUT/stability.txt | head -10 >> $S
for round in 1 2; do
    for bench in gpu_render_bench-base gpu_render_bench; do
        t "$bench round $round"
        timeout 150 $B/$bench --work $W/bench --views 8 --repeats 10 > $W/bench.txt 2>&1
        cp $W/bench.txt $OUT/$bench-$round.txt
        grep -E "split|nearest|linear|dense|cold" $W/bench.txt | head -20 | awk '{print "  " $0}' >> $S
    done
done
t done
