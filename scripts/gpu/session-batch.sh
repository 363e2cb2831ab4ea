#!/bin/bash
# The GPU batch for issues 9, 10 and 12, one device call (every step bounded; the whole stays
# under ~550 s of the 600 s a call may take), the most needed first: the engine tests and
# cuda_test with the CUDA backend, sessions on one renderer (session_bench), the load test's
# targets (svr-loadtest: 1×1080p q80, 8 and 32 sessions at 800×600, a sweep to 64), the
# small-pool render benchmark (cold start, decoded size), JPEG on this CPU, memcheck. Build and
# fill .gpu first, then run through the device tool with .gpu carried:
#   cmake --preset gpu && cmake --build build-gpu -j2 --target svr-server svr-preprocess \
#       svr-loadtest cuda_test engine_test session_bench gpu_render_bench jpeg_bench
#   mkdir -p .gpu && cp build-gpu/bin/{svr-server,svr-preprocess,svr-loadtest,cuda_test,engine_test,session_bench,gpu_render_bench,jpeg_bench} .gpu/
#   strip .gpu/*; cp scripts/gpu/{session-batch,loadtest-targets}.sh .gpu/   (then: bash .gpu/session-batch.sh)
B=$(dirname "$0"); W=/tmp/wb; mkdir -p $W/data
S=$OUT/summary.txt
nvidia-smi -L | tee $S; date -u >> $S
t() { echo "== $* $(date +%T)" >> $S; }
t engine_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 60 $B/engine_test > $W/engine.txt 2>&1; tail -3 $W/engine.txt >> $S
t cuda_test
SVR_PROGRESS=0 timeout 60 $B/cuda_test > $W/cuda.txt 2>&1; tail -3 $W/cuda.txt >> $S
grep -E "FAILED|Failure" $W/engine.txt $W/cuda.txt | head -20 >> $S
t build ct
timeout 40 $B/svr-preprocess build phantom:ct:512x512x400 -o $W/data/ct --quiet >> $S 2>&1
t session_bench
timeout 50 $B/session_bench --backend cuda --dataset $W/data/ct --size 1920x1080 --sessions 1,8,1,8 --frames 150 --views 16 > $OUT/session.txt 2>&1
timeout 50 $B/session_bench --backend cuda --dataset $W/data/ct --size 800x600 --sessions 1,8,32,1,32 --frames 100 --views 16 >> $OUT/session.txt 2>&1
t loadtest
. "$B/loadtest-targets.sh"
loadtestTargets $B $W 10
timeout 80 $L --sweep 1,2,4,8,16,32,64 --duration 4 --stagger 50 --size 800x600 --out $OUT/lt-sweep.json >> $OUT/loadtest.txt 2>&1
loadtestServerStop $W
t gpu_render_bench
timeout 60 $B/gpu_render_bench --work $W/g --views 4 --repeats 5 --small-pool-mb 213 > $OUT/gpu_render_bench.txt 2>&1
t jpeg
timeout 25 $B/jpeg_bench --dataset $W/data/ct --reps 31 >> $OUT/session.txt 2>&1
t memcheck
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 50 compute-sanitizer --tool memcheck $B/engine_test --gtest_filter='Output.*:Cancel.A*:BrokenBrick.*' > $W/memcheck.txt 2>&1; tail -4 $W/memcheck.txt >> $S
t done
