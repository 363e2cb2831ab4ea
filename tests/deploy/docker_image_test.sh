#!/usr/bin/env bash
# docker_image_test: the svr image end to end on this machine. Builds it with
# docker/build-image.sh (dockerd --bridge=none --iptables=false, the debootstrap base, docker
# build --network host), runs it with host networking on a free loopback port, and checks:
# GET /healthz answers 200, POST /api/v1/render gives a 64x64 PNG, the server runs as a non-root
# user, the image's HEALTHCHECK reports healthy, every shared library resolves in the image, no
# compiler is left in it, and SIGTERM (docker stop) ends the server with status 0.
# The container is removed on exit. Exit 77 (ctest: skipped) with one line where dockerd cannot
# start. Env: SVR_TEST_IMAGE (default svr:latest), SVR_TEST_BUILD_TIMEOUT (s, default 1500).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
docker=/usr/bin/docker
image=${SVR_TEST_IMAGE:-svr:latest}
name=svr-image-test-$$
work=$(mktemp -d)
t0=$(date +%s)
cleanup() {
    "$docker" rm -f "$name" >/dev/null 2>&1 || true
    rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "docker_image_test: FAIL: $*" >&2; exit 1; }
elapsed() { echo $(( $(date +%s) - t0 )); }

# 1. The image, built the way the docs say (77: dockerd cannot start here).
rc=0
timeout --kill-after=10 "${SVR_TEST_BUILD_TIMEOUT:-1500}" "$root/docker/build-image.sh" "$image" \
    >"$work/build.log" 2>&1 || rc=$?
if [ "$rc" -eq 77 ]; then
    grep -h 'SKIP' "$work/build.log" >&2 || echo "docker_image_test: SKIP: dockerd cannot start here" >&2
    exit 77
fi
[ "$rc" -eq 0 ] || { tail -n 40 "$work/build.log" >&2; fail "docker/build-image.sh exited $rc"; }
built=$(elapsed)
size=$("$docker" image inspect -f '{{.Size}}' "$image")
echo "docker_image_test: $image built in ${built} s, $((size / 1000000)) MB"

# 2. Nothing of the build stage in the runtime image; every library the binaries need is there.
"$docker" run --rm --network host --entrypoint /bin/sh "$image" -c \
    'for t in cc gcc g++ c++ cmake make; do command -v $t && exit 1; done; exit 0' >/dev/null ||
    fail "the runtime image holds a compiler or build tool"
libs=$("$docker" run --rm --network host --entrypoint /usr/bin/ldd "$image" \
       /usr/local/bin/svr-server /usr/local/bin/svr-preprocess)
! grep -q 'not found' <<<"$libs" || fail "missing shared libraries in the image: $(grep 'not found' <<<"$libs" | tr -s ' \t\n' ' ')"

# 3. A container with host networking on a free loopback port (never the default bridge).
port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
base=http://127.0.0.1:$port
"$docker" run -d --name "$name" --network host -e SVR_LISTEN="127.0.0.1:$port" \
    --health-interval 1s --health-start-period 1s --health-timeout 4s \
    "$image" >/dev/null
[ "$("$docker" inspect -f '{{.HostConfig.NetworkMode}}' "$name")" = host ] || fail "the container is not on the host network"

code=000
for _ in $(seq 1 100); do
    code=$(curl -s -o "$work/healthz" -w '%{http_code}' --max-time 2 "$base/healthz" || true)
    [ "$code" = 200 ] && break
    [ "$("$docker" inspect -f '{{.State.Running}}' "$name")" = true ] ||
        { "$docker" logs "$name" >&2 || true; fail "the container exited"; }
    sleep 0.2
done
[ "$code" = 200 ] || { "$docker" logs "$name" >&2 || true; fail "GET /healthz answered $code"; }
grep -q '"status": *"ok"' "$work/healthz" || fail "GET /healthz: $(cat "$work/healthz")"
echo "docker_image_test: /healthz 200 after $(( $(elapsed) - built )) s: $(cat "$work/healthz")"

# 4. An HTTP render of the image's sample dataset (docs/PROTOCOL.md).
dataset=$(curl -s --max-time 5 "$base/api/v1/datasets" | python3 -c 'import json, sys; print(json.load(sys.stdin)["datasets"][0]["name"])') ||
    fail "GET /api/v1/datasets lists no dataset"
code=$(curl -s --max-time 60 -o "$work/frame.png" -D "$work/headers" -w '%{http_code}' \
            -H 'Content-Type: application/json' -X POST "$base/api/v1/render" \
            -d "{\"dataset\": \"$dataset\", \"size\": [64, 64], \"format\": \"png\"}" || true)
[ "$code" = 200 ] || fail "POST /api/v1/render answered $code: $(head -c 300 "$work/frame.png")"
grep -qi '^content-type: image/png' "$work/headers" || fail "the render is not image/png"
python3 - "$work/frame.png" <<'PY' || fail "the render is not a 64x64 PNG"
import struct, sys
data = open(sys.argv[1], 'rb').read()
assert data[:8] == b'\x89PNG\r\n\x1a\n' and data[12:16] == b'IHDR', 'not a PNG'
assert struct.unpack('>II', data[16:24]) == (64, 64), struct.unpack('>II', data[16:24])
PY
echo "docker_image_test: POST /api/v1/render ($dataset): a 64x64 PNG of $(stat -c %s "$work/frame.png") bytes"

# 5. Not root: the image's user, and the server process as the host's kernel sees it.
[ "$("$docker" exec "$name" id -u)" != 0 ] || fail "the container runs as root"
pid=$("$docker" inspect -f '{{.State.Pid}}' "$name")
uid=$(awk '/^Uid:/ {print $2}' "/proc/$pid/status")
[ "$uid" != 0 ] || fail "svr-server (host pid $pid) runs as uid 0"
echo "docker_image_test: svr-server runs as uid $uid ($("$docker" exec "$name" id -un))"

# 6. The image's HEALTHCHECK (bash /dev/tcp, no curl in the image) says healthy.
"$docker" exec "$name" /usr/local/bin/svr-healthcheck || fail "svr-healthcheck failed in the container"
health=unknown
for _ in $(seq 1 50); do
    health=$("$docker" inspect -f '{{.State.Health.Status}}' "$name")
    [ "$health" = healthy ] && break
    sleep 0.2
done
[ "$health" = healthy ] || fail "the container's health is '$health'"

# 7. SIGTERM: the server stops within docker stop's 5 s and exits 0.
"$docker" stop -t 5 "$name" >/dev/null
status=$("$docker" inspect -f '{{.State.ExitCode}}' "$name")
[ "$status" = 0 ] || { "$docker" logs --tail 20 "$name" >&2 || true; fail "svr-server exited $status on SIGTERM"; }
echo "docker_image_test: PASS in $(elapsed) s (build ${built} s, image $((size / 1000000)) MB)"
