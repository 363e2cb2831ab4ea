#!/usr/bin/env bash
# Builds the svr images on a machine that reaches no image registry: starts dockerd
# (docker/start-dockerd.sh), makes the base image when debian:bookworm is absent
# (docker/make-base-image.sh), then `docker build --network host` of docker/Dockerfile.
# Usage: docker/build-image.sh [TAG] [docker build options...]   (root)
#   TAG defaults to svr:latest; e.g. docker/build-image.sh svr:ct --build-arg SAMPLE=cranium
# Env: SVR_BUILD_NGINX=1 also builds svr-nginx:latest (docker/Dockerfile.nginx, for compose.yaml).
# Exit status 77 when dockerd cannot start here (start-dockerd.sh's message says why).
set -euo pipefail
cd "$(dirname "$0")/.."
docker=/usr/bin/docker

tag=svr:latest
if [ $# -gt 0 ] && [ "${1#-}" = "$1" ]; then tag=$1; shift; fi

docker/start-dockerd.sh            # exits 77 where dockerd cannot start
base=$(docker/make-base-image.sh)
echo "build-image: docker build --network host --build-arg BASE=$base -f docker/Dockerfile -t $tag ." >&2
start=$(date +%s)
log=$(mktemp)
trap 'rm -f "$log"' EXIT
set -o pipefail
"$docker" build --network host --build-arg BASE="$base" -f docker/Dockerfile -t "$tag" "$@" . |
    tee "$log" >&2
# The build stage (the last layer before the runtime stage's FROM) gets the tag svr-build:latest,
# so it stays as the next build's layer cache while the build stages of earlier builds, untagged,
# are pruned (each is about 1 GB).
stage=$(awk '/^Step [0-9]+\/[0-9]+ : FROM/ { n++; if (n == 2) { print id; exit } }
             /^ ---> [0-9a-f]+$/ { id = $2 }' "$log")
if [ -n "$stage" ]; then
    "$docker" tag "$stage" svr-build:latest
    "$docker" image prune -f --filter label=svr.stage >/dev/null || true
fi
if [ "${SVR_BUILD_NGINX:-0}" = 1 ]; then
    "$docker" build --network host --build-arg BASE="$base" -f docker/Dockerfile.nginx -t svr-nginx:latest docker
fi
size=$("$docker" image inspect -f '{{.Size}}' "$tag" | awk '{printf "%.0f MB", $1/1e6}')
echo "build-image: $tag built in $(( $(date +%s) - start )) s ($size)" >&2
