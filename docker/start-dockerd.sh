#!/usr/bin/env bash
# Makes sure a Docker daemon answers, the way these machines allow it: installs Debian's docker.io,
# docker-compose and debootstrap when missing, then, when no daemon answers, starts
# `dockerd --bridge=none --iptables=false` in the background (no default bridge network, no
# iptables rules: every container runs with host networking, so traffic stays on loopback) and
# waits up to 20 s for `docker info`, then checks that it can really make and run a container
# (inside an unprivileged container dockerd answers but can mount nothing).
# Usage: docker/start-dockerd.sh        (root; the daemon's log: $SVR_DOCKERD_LOG,
#                                        default /var/log/svr-dockerd.log)
# Exit status: 0 when a daemon answers; 77 (one line on stderr) when dockerd cannot start here,
# for example as a non-root user or inside an unprivileged container; 1 on other errors.
set -euo pipefail

# Debian's client and daemon, by path: another `docker` (e.g. /usr/local/bin/docker) may come first.
docker=/usr/bin/docker
dockerd=/usr/sbin/dockerd
log=${SVR_DOCKERD_LOG:-/var/log/svr-dockerd.log}

skip() { echo "start-dockerd: SKIP: $*" >&2; exit 77; }

if [ ! -x "$docker" ] || [ ! -x "$dockerd" ] || ! command -v docker-compose >/dev/null ||
   ! command -v debootstrap >/dev/null; then
    [ "$(id -u)" -eq 0 ] || skip "docker.io/docker-compose/debootstrap are missing and installing them needs root"
    echo "start-dockerd: installing docker.io docker-compose debootstrap" >&2
    { apt-get update -qq &&
      DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
          docker.io docker-compose debootstrap; } >&2 ||
        skip "apt-get install docker.io docker-compose debootstrap failed"
fi

# A daemon that answers may still be unable to unpack a layer or start a container (an
# unprivileged container: no mount namespace, vfs only): import a one-file image holding the
# static tini of docker.io and run it, host network.
probe() {
    local tini tmp out rc=0
    tini=$(readlink -f /usr/bin/docker-init 2>/dev/null || true)
    [ -x "$tini" ] || return 0   # nothing static to run: trust `docker info`
    tmp=$(mktemp -d)
    cp "$tini" "$tmp/init"
    out=$({ tar -C "$tmp" -c init | "$docker" import - svr-dockerd-probe:latest >/dev/null &&
            "$docker" run --rm --network host svr-dockerd-probe:latest /init --version >/dev/null; } 2>&1) || rc=$?
    rm -rf "$tmp"
    "$docker" rmi svr-dockerd-probe:latest >/dev/null 2>&1 || true
    [ $rc -eq 0 ] || skip "dockerd runs but cannot make or run a container here (unprivileged container?): $(tr -s '\n' ' ' <<<"$out" | cut -c1-200)"
}

if "$docker" info >/dev/null 2>&1; then probe; exit 0; fi

if [ "$(id -u)" -ne 0 ]; then
    [ -S /var/run/docker.sock ] &&
        skip "the Docker daemon at /var/run/docker.sock does not answer this user (root or group docker needed)"
    skip "no Docker daemon answers and starting dockerd needs root"
fi
if [ -e /var/run/docker.pid ] && kill -0 "$(cat /var/run/docker.pid)" 2>/dev/null; then
    echo "start-dockerd: dockerd (pid $(cat /var/run/docker.pid)) is starting; waiting" >&2
else
    rm -f /var/run/docker.pid
    mkdir -p "$(dirname "$log")"
    # setsid: the daemon outlives this script and the test that called it.
    setsid "$dockerd" --bridge=none --iptables=false >>"$log" 2>&1 </dev/null &
fi
for _ in $(seq 1 40); do
    if "$docker" info >/dev/null 2>&1; then
        probe
        echo "start-dockerd: dockerd is up (log: $log)" >&2
        exit 0
    fi
    sleep 0.5
done
why=$(grep -E 'level=(fatal|error)|failed to start' "$log" 2>/dev/null | tail -n1 | sed 's/^time="[^"]*" //' | cut -c1-200)
skip "dockerd did not start within 20 s${why:+: $why} (log: $log)"
