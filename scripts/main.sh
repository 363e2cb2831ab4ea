#!/usr/bin/env bash
# The main job: install what is missing, build, fetch the sample volumes, and summarise them.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh build
scripts/build.sh
scripts/fetch-samples.sh data/samples
for f in data/samples/*.nhdr data/samples/*.nii.gz; do
    [ -e "$f" ] || continue
    echo "== $f"
    build/bin/svr-preprocess info "$f" --summary
done
