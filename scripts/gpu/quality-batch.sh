#!/bin/bash
# Issue 13 on the GPU: svr-bench (CUDA) on the head CT and the MRI, the renderer as it is and as
# it was (--no-uniform-normals --linear-jitter off), kernel times and image errors.
# Fill .gpu-q first (build-gpu as for session-batch.sh, plus the svr-bench target):
#   mkdir -p .gpu-q/samples && cp build-gpu/bin/{svr-bench,svr-preprocess} .gpu-q/ && strip .gpu-q/svr-*
#   cp data/samples/{cranium.nhdr,cranium.raw,ch2.nii.gz} .gpu-q/samples/
#   cp scripts/gpu/quality-batch.sh .gpu-q/        (then, carrying .gpu-q: bash .gpu-q/quality-batch.sh)
B=$(dirname "$0"); W=/tmp/qb; mkdir -p $W
S=$OUT/summary.txt
nvidia-smi -L | tee $S; date -u >> $S
timeout 60 $B/svr-preprocess build $B/samples/cranium.nhdr -o $W/cranium --quiet >> $S 2>&1
timeout 60 $B/svr-preprocess build $B/samples/ch2.nii.gz -o $W/ch2 --quiet >> $S 2>&1
for mode in after before; do
  extra=""; [ $mode = before ] && extra="--no-uniform-normals --linear-jitter off"
  timeout 120 $B/svr-bench --name cranium-bone --out $OUT/$mode --dataset $W/cranium --preset ct-bone --backend cuda --repeats 5 $extra > $OUT/$mode-ct.log 2>&1
  timeout 120 $B/svr-bench --name mri --out $OUT/$mode --dataset $W/ch2 --preset mri --backend cuda --repeats 5 $extra > $OUT/$mode-mri.log 2>&1
  echo "== $mode" >> $S
  for f in $OUT/$mode/*-summary.csv; do awk -F, 'NR>1{printf "%s %-8s %5s kernel=%7.3f psnr=%6.2f ssim=%.4f dE=%6.3f\n",$1,$3,$4,$8,$14,$15,$16}' $f >> $S; done
done
date -u >> $S
