#!/usr/bin/env bash
# The main job: install what is missing, build, fetch the sample volumes, summarise them, build
# their split-voxel datasets (once) and render the CT, then serve them and the browser viewer
# with svr-server on 127.0.0.1:8080 until Ctrl-C.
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
# The three samples as split-voxel datasets (each built once, again when its sample file is
# newer than the dataset; delete its folder to rebuild).
for sample in cranium:data/samples/cranium.nhdr ch2:data/samples/ch2.nii.gz aal:data/samples/aal.nii.gz; do
    name=${sample%%:*}
    if [ -f "data/datasets/$name/bricks.db" ] && ! [ "${sample#*:}" -nt "data/datasets/$name/bricks.db" ]; then
        echo "== data/datasets/$name is built (delete it to rebuild)"
    else
        echo "== building data/datasets/$name"
        $bin/svr-preprocess build "${sample#*:}" -o "data/datasets/$name" --overwrite
    fi
done
$bin/svr-preprocess info data/datasets/cranium --summary
$bin/svr-render data/datasets/cranium -o data/cranium.png --backend cpu --size 800x600 >/dev/null
echo "rendered data/cranium.png (split voxels, anterior view, CPU backend)"

echo "== viewer: open http://127.0.0.1:8080/ in a browser (API: docs/PROTOCOL.md); Ctrl-C stops the server"
exec $bin/svr-server --data data/datasets --listen 127.0.0.1:8080 --web web
