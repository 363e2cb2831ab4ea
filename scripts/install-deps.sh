#!/usr/bin/env bash
# Installs the Debian 12 packages svr needs that are missing (nothing else is touched).
# Usage: scripts/install-deps.sh [build|test|eval|peer]. test adds Xvfb for svr-client's window test,
# Chromium, Node.js and npm for the browser viewer's tests, Docker, docker-compose, debootstrap,
# kubectl, nginx and openssl for tests/deploy, clang-14 for tests/fuzz, slowhttptest and wrk for
# tests/faults; eval adds gnuplot for scripts/eval.sh's charts; peer adds VTK's Python bindings
# and Xvfb for tests/bench/cpu_peer_bench.sh.
set -euo pipefail

what=${1:-build}
packages=(
    build-essential cmake pkg-config ca-certificates
    libboost-dev liblzo2-dev libdb5.3++-dev libturbojpeg0-dev libpng-dev zlib1g-dev
    nlohmann-json3-dev libgtest-dev
    libsdl2-dev       # svr-client's window (built only when SDL2 is found)
    dpkg-dev          # dpkg-deb, to unpack the sample-data packages without installing them
)
if [ "$what" = test ]; then
    packages+=(xvfb xauth)   # svr-client's window test runs under a virtual X server
    packages+=(chromium nodejs npm) # tests/web: the viewer in headless Chromium (playwright-core)
    packages+=(docker.io docker-compose debootstrap curl) # tests/deploy: the image, compose.yaml
    packages+=(nginx-light openssl) # tests/deploy: three servers behind nginx, TLS (run-local.sh)
    packages+=(clang-14 libclang-rt-14-dev) # tests/fuzz: libFuzzer with ASan and UBSan
    packages+=(slowhttptest wrk) # tests/faults: slowloris, slow reads and floods on loopback
    # tests/deploy: kubectl for docker/k8s/. Debian's kubernetes-client ships /usr/bin/kubectl, so
    # it is left out where another kubectl (e.g. Google Cloud SDK's package) owns that path.
    command -v kubectl >/dev/null || packages+=(kubernetes-client)
fi
if [ "$what" = eval ]; then
    packages+=(gnuplot-nox)
fi
if [ "$what" = peer ]; then
    packages+=(python3-vtk9 python3-numpy xvfb xauth)
fi

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
        # a nodejs that bundles npm (NodeSource's) conflicts with Debian's npm package
        [ "$p" = npm ] && command -v npm >/dev/null && continue
        missing+=("$p")
    fi
done
[ ${#missing[@]} -eq 0 ] && exit 0

sudo=""
if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null || { echo "install-deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo=sudo
fi
echo "install-deps: installing ${missing[*]}" >&2
# The services these packages bring (nginx on port 80, dockerd with its bridge network) are not
# started by the install: the tests start their own, on loopback (Debian's policy-rc.d hook).
if [ ! -e /usr/sbin/policy-rc.d ]; then
    printf '#!/bin/sh\nexit 101\n' | $sudo tee /usr/sbin/policy-rc.d >/dev/null
    $sudo chmod 755 /usr/sbin/policy-rc.d
    trap '$sudo rm -f /usr/sbin/policy-rc.d' EXIT
fi
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >&2
