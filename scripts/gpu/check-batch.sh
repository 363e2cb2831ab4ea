#!/bin/bash
# One short device call after a renderer change (issue 13): the CUDA backend against the CPU
# (cuda_test), the engine and stability tests on the CUDA backend, and svr-bench's kernel times
# and errors on the head CT for split and nearest, split planes as edge bands (the default) and
# as steps (--split-edge 0). Every step bounded; about 300 s. Fill .gpu-q first:
#   cmake --build build-gpu --target svr-bench svr-preprocess cuda_test engine_test stability_test
#   cp build-gpu/bin/{svr-bench,svr-preprocess,cuda_test,engine_test,stability_test} .gpu-q/
#   strip .gpu-q/svr-* .gpu-q/*_test; cp data/samples/{cranium.nhdr,cranium.raw} .gpu-q/samples/
#   cp scripts/gpu/check-batch.sh .gpu-q/         (then, carrying .gpu-q: bash .gpu-q/check-batch.sh)
B=$(dirname "$0"); W=/tmp/cb; mkdir -p $W
S=$OUT/summary.txt
nvidia-smi -L | tee $S; date -u >> $S
t() { echo "== $* $(date +%T)" >> $S; }
t cuda_test
SVR_PROGRESS=0 timeout 60 $B/cuda_test > $OUT/cuda_test.txt 2>&1; tail -3 $OUT/cuda_test.txt >> $S
t engine_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 60 $B/engine_test > $OUT/engine_test.txt 2>&1; tail -3 $OUT/engine_test.txt >> $S
t stability_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 60 $B/stability_test > $OUT/stability_test.txt 2>&1; tail -3 $OUT/stability_test.txt >> $S
grep -h -E "FAILED|Failure" $OUT/*_test.txt | head -20 >> $S
t build cranium
timeout 40 $B/svr-preprocess build $B/samples/cranium.nhdr -o $W/cranium --quiet >> $S 2>&1
for edge in 2 0; do
  t svr-bench edge $edge
  timeout 70 $B/svr-bench --name cranium-bone --out $OUT/edge$edge --dataset $W/cranium --preset ct-bone --backend cuda --repeats 5 --methods split,nearest --taus 1,4,8,16 --split-edge $edge > $OUT/edge$edge.log 2>&1
  for f in $OUT/edge$edge/*-summary.csv; do awk -F, 'NR>1{printf "%-8s %5s kernel=%7.3f psnr=%6.2f ssim=%.4f dE=%6.3f\n",$3,$4,$8,$14,$15,$16}' $f >> $S; done
done
t done
