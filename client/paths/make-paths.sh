#!/usr/bin/env bash
# Writes the camera paths of client/paths/ for the sample datasets (scripts/fetch-samples.sh,
# built as data/datasets/NAME) with svr-loadtest make-path. Their grids are given here, so no
# data and no server are needed: the start is each dataset's default view, computed from the
# grid as the server computes it.
#   client/paths/make-paths.sh [BUILD_DIR]      (default build)
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin=${1:-$root/build}/bin/svr-loadtest
out=$root/client/paths
[ -x "$bin" ] || { echo "make-paths: $bin is missing: build the svr-loadtest target first" >&2; exit 1; }

# cranium: invesalius-examples head CT, 256x256x108 at 0.957 x 0.957 x 1.5 mm.
cranium=(--dims 256x256x108 --spacing 0.957031,0.957031,1.5)
# ch2: Colin27 T1 MRI and aal: the AAL atlas on the same grid, 181x217x181 at 1 mm.
mni=(--dims 181x217x181 --spacing 1,1,1)

"$bin" make-path "${cranium[@]}" --kind orbit --bursts 4 --steps 60 --step-ms 16 --degrees 45 --still-ms 1200 -o "$out/cranium-orbit.json"
"$bin" make-path "${cranium[@]}" --kind zoom-pan --bursts 4 --steps 60 --step-ms 16 --zoom 0.5 --pan 0.2 --still-ms 1200 -o "$out/cranium-zoom-pan.json"
"$bin" make-path "${mni[@]}" --kind orbit --bursts 4 --steps 60 --step-ms 16 --degrees 45 --still-ms 1200 -o "$out/ch2-orbit.json"
"$bin" make-path "${mni[@]}" --kind orbit --bursts 6 --steps 40 --step-ms 16 --degrees 60 --still-ms 800 -o "$out/aal-orbit.json"
