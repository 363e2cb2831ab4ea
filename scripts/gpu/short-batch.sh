#!/bin/bash
# The most needed GPU figures in one short device call (about 270 s) for a session with little
# device time left: the CUDA backend against the CPU (cuda_test), sessions on one renderer
# (session_bench, issue 9), the load test's 1080p q80 and 8/32-session runs (issue 10, 12),
# svr-bench's kernel times and errors on the head CT (issue 13), the engine tests on CUDA.
# Results go to $OUT as each step ends, so a cut-off call still brings back what ran.
# Uses the binaries of the full bundle (see check-batch.sh): bash gpu-all/short-batch.sh
B=${B:-$(dirname "$0")}; W=/tmp/sb; mkdir -p $W/data
S=$OUT/summary.txt
nvidia-smi -L | tee $S; date -u >> $S; cat $B/COMMIT >> $S 2>/dev/null
t() { echo "== $* $(date +%T)" >> $S; }
t cuda_test
SVR_PROGRESS=0 timeout 45 $B/cuda_test > $OUT/cuda_test.txt 2>&1; tail -3 $OUT/cuda_test.txt >> $S
grep -h -E "FAILED|Failure" $OUT/cuda_test.txt | head -10 >> $S
t build ct
timeout 30 $B/svr-preprocess build phantom:ct:512x512x400 -o $W/data/ct --quiet >> $S 2>&1
t session_bench
timeout 40 $B/session_bench --backend cuda --dataset $W/data/ct --size 800x600 --sessions 1,8,32,1,32 --frames 80 --views 16 > $OUT/session.txt 2>&1
t loadtest
. "$(dirname "$0")/loadtest-targets.sh"
loadtestTargets $B $W 8
loadtestServerStop $W
t build cranium
timeout 30 $B/svr-preprocess build $B/samples/cranium.nhdr -o $W/cranium --quiet >> $S 2>&1
t svr-bench
timeout 50 $B/svr-bench --name cranium-bone --out $W/eval --dataset $W/cranium --preset ct-bone --backend cuda --repeats 5 --methods split,nearest --taus 1,8 > $OUT/eval.log 2>&1
for f in $W/eval/*-summary.csv; do awk -F, 'NR>1{printf "%-8s %5s kernel=%7.3f psnr=%6.2f ssim=%.4f dE=%6.3f\n",$3,$4,$8,$14,$15,$16}' $f >> $S; done
t engine_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 45 $B/engine_test > $OUT/engine_test.txt 2>&1; tail -3 $OUT/engine_test.txt >> $S
grep -h -E "FAILED|Failure" $OUT/engine_test.txt | head -10 >> $S
t done
