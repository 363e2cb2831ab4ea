#!/bin/bash
# Issues 9 and 10 batch on the GPU machine (run through the device tool with .gpu carried), the
# most needed first: the engine tests with the CUDA backend, the session and stream benchmarks,
# the render benchmark (truly cold start, measured decoded size), cuda_test, JPEG encoding on the
# GPU machine's CPU, compute-sanitizer memcheck. Build and fill .gpu first:
#   cmake --preset gpu && cmake --build build-gpu -j2 --target svr-server stream_bench jpeg_bench \
#       cuda_test engine_test session_bench gpu_render_bench svr-preprocess
#   cp build-gpu/bin/{svr-server,stream_bench,jpeg_bench,cuda_test,engine_test,session_bench,gpu_render_bench,svr-preprocess} .gpu/
#   strip .gpu/*; cp scripts/gpu/engine-and-server.sh .gpu/        (then: bash .gpu/engine-and-server.sh)
B=$(dirname "$0"); W=/tmp/w9; mkdir -p $W/data
nvidia-smi -L | tee $OUT/summary.txt
date -u >> $OUT/summary.txt
t() { echo "== $* $(date +%T)" >> $OUT/summary.txt; }
t engine_test cuda
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 90 $B/engine_test > $OUT/engine_cuda.txt 2>&1; tail -3 $OUT/engine_cuda.txt >> $OUT/summary.txt
t build ct
timeout 60 $B/svr-preprocess build phantom:ct:512x512x400 -o $W/data/ct --quiet >> $OUT/summary.txt 2>&1
t session 1080
timeout 80 $B/session_bench --backend cuda --dataset $W/data/ct --size 1920x1080 --sessions 1,8,1,8 --frames 300 --views 16 > $OUT/session.txt 2>&1
t session 800
timeout 80 $B/session_bench --backend cuda --dataset $W/data/ct --size 800x600 --sessions 1,8,32,1,32 --frames 200 --views 16 >> $OUT/session.txt 2>&1
t server
$B/svr-server --data $W/data --listen 127.0.0.1:18080 --backend cuda > $W/server.log 2>&1 &
sleep 3
timeout 45 $B/stream_bench --port 18080 --dataset ct --size 1920x1080 --inputs 300 --rate 120 --seconds 5 > $OUT/stream.txt 2>&1
timeout 45 $B/stream_bench --port 18080 --dataset ct --size 800x600 --inputs 300 --rate 120 --seconds 5 >> $OUT/stream.txt 2>&1
kill -TERM %1; wait; tail -5 $W/server.log >> $OUT/stream.txt
t gpu_render_bench
timeout 120 $B/gpu_render_bench --work $W/g --views 8 --repeats 10 --small-pool-mb 213 > $OUT/gpu_render_bench.txt 2>&1
t cuda_test
SVR_PROGRESS=0 timeout 90 $B/cuda_test > $OUT/cuda_test.txt 2>&1; tail -3 $OUT/cuda_test.txt >> $OUT/summary.txt
t jpeg
timeout 40 $B/jpeg_bench --dataset $W/data/ct --reps 51 >> $OUT/stream.txt 2>&1
t memcheck
SVR_TEST_BACKEND=cuda SVR_PROGRESS=0 timeout 60 compute-sanitizer --tool memcheck $B/engine_test --gtest_filter='Output.*:Cancel.A*:BrokenBrick.*' > $OUT/memcheck.txt 2>&1; tail -4 $OUT/memcheck.txt >> $OUT/summary.txt
t done
