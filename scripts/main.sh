#!/usr/bin/env bash
# The main job: install what is missing, build, fetch the sample volumes, summarise them, build
# the sample CT's split-voxel dataset and render it.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh build
scripts/build.sh
scripts/fetch-samples.sh data/samples
bin=build/bin
for f in data/samples/cranium.nhdr data/samples/ch2.nii.gz data/samples/aal.nii.gz; do
    echo "== $f"
    $bin/svr-preprocess info "$f" --summary
done
echo "== building the CT dataset"
$bin/svr-preprocess build data/samples/cranium.nhdr -o data/datasets/cranium --overwrite
$bin/svr-preprocess info data/datasets/cranium --summary
$bin/svr-render data/datasets/cranium -o data/cranium.png --backend cpu --size 800x600 >/dev/null
echo "rendered data/cranium.png (split voxels, default view, CPU backend)"
