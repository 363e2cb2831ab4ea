#!/usr/bin/env bash
# The main job: install what is missing, build, fetch the sample volumes, summarise them, build
# the sample CT's split-voxel dataset (once) and render it, then serve it with svr-server on
# 127.0.0.1:8080 until Ctrl-C.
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
if [ -f data/datasets/cranium/bricks.db ]; then
    echo "== the CT dataset is built (data/datasets/cranium; delete it to rebuild)"
else
    echo "== building the CT dataset"
    $bin/svr-preprocess build data/samples/cranium.nhdr -o data/datasets/cranium --overwrite
fi
$bin/svr-preprocess info data/datasets/cranium --summary
$bin/svr-render data/datasets/cranium -o data/cranium.png --backend cpu --size 800x600 >/dev/null
echo "rendered data/cranium.png (split voxels, default view, CPU backend)"

# The viewer's files, once the web viewer exists (built into web/dist, or plain in web/).
web=()
if [ -f web/dist/index.html ]; then web=(--web web/dist); elif [ -f web/index.html ]; then web=(--web web); fi
echo "== serving data/datasets: open http://127.0.0.1:8080/ (API: docs/PROTOCOL.md); Ctrl-C stops it"
exec $bin/svr-server --data data/datasets --listen 127.0.0.1:8080 "${web[@]}"
