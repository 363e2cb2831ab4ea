#!/usr/bin/env bash
# Builds the GPU image (docker/Dockerfile.cuda) from binaries already built on the host with
# `cmake --preset gpu` (static, sm_90): stages BIN_DIR/svr-server, BIN_DIR/svr-preprocess, web/
# and the entrypoint scripts into a temporary build context and runs `docker build --network host`
# on the base of docker/make-base-image.sh. Running the image needs a GPU and the NVIDIA container
# toolkit (`docker run --gpus all --network host svr-cuda:latest`).
# Usage: docker/build-cuda-image.sh [BIN_DIR (build-gpu/bin)] [TAG (svr-cuda:latest)]   (root)
# Exit status 77 when dockerd cannot start here.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-build-gpu/bin}
tag=${2:-svr-cuda:latest}
for b in svr-server svr-preprocess; do
    [ -x "$bin/$b" ] || { echo "build-cuda-image: $bin/$b is missing: cmake --preset gpu && cmake --build build-gpu --target svr-server svr-preprocess" >&2; exit 1; }
done
if ldd "$bin/svr-server" 2>/dev/null | grep -Eq 'lzo|db_cxx|turbojpeg|stdc\+\+|cudart'; then
    echo "build-cuda-image: $bin/svr-server is not the static build (ldd shows shared dependencies)" >&2; exit 1
fi
docker/start-dockerd.sh
base=$(docker/make-base-image.sh)
ctx=$(mktemp -d)
trap 'rm -rf "$ctx"' EXIT
mkdir -p "$ctx/bin" "$ctx/docker"
cp "$bin/svr-server" "$bin/svr-preprocess" "$ctx/bin/"
cp docker/Dockerfile.cuda docker/entrypoint.sh docker/healthcheck.sh "$ctx/docker/"
cp -r web "$ctx/web"
/usr/bin/docker build --network host --build-arg BASE="$base" -f "$ctx/docker/Dockerfile.cuda" -t "$tag" "$ctx"
echo "build-cuda-image: $tag ($(/usr/bin/docker image inspect -f '{{.Size}}' "$tag" | awk '{printf "%.0f MB", $1/1e6}'))" >&2
