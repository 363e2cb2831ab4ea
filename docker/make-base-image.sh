#!/usr/bin/env bash
# Makes a Debian 12 base image for docker/Dockerfile where no image registry is reachable.
# When image debian:bookworm is present it prints that; otherwise it builds (once) a minimal
# root filesystem with `debootstrap --variant=minbase bookworm` from the Debian mirror this host's
# apt uses and imports it as svr-base:bookworm. Prints the image name to pass as
# `docker build --build-arg BASE=<name>`. Idempotent: an existing svr-base:bookworm is kept.
# Usage: docker/make-base-image.sh [IMAGE_NAME]   (root; dockerd running: docker/start-dockerd.sh)
# Env: SVR_DEBIAN_MIRROR overrides the mirror; SVR_BASE_FORCE=1 rebuilds svr-base even when
# debian:bookworm exists.
set -euo pipefail

image=${1:-svr-base:bookworm}
docker=/usr/bin/docker   # Debian's docker.io client (another `docker` may come first in PATH)
[ -x "$docker" ] || docker=$(command -v docker)

if "$docker" image inspect "$image" >/dev/null 2>&1; then
    echo "$image"; exit 0
fi
if [ "${SVR_BASE_FORCE:-0}" != 1 ] && "$docker" image inspect debian:bookworm >/dev/null 2>&1; then
    echo debian:bookworm; exit 0
fi

# The Debian mirror apt uses here (deb822 .sources or one-line .list), security suites aside.
mirror=${SVR_DEBIAN_MIRROR:-}
if [ -z "$mirror" ]; then
    mirror=$(cat /etc/apt/sources.list /etc/apt/sources.list.d/*.list /etc/apt/sources.list.d/*.sources \
                 2>/dev/null |
             grep -Eo 'https?://[^ ]+/debian/?( |$)' | grep -v security | head -n1 | tr -d ' ') || true
    mirror=${mirror:-http://deb.debian.org/debian}
fi

command -v debootstrap >/dev/null || { echo "make-base-image: debootstrap is missing (apt-get install debootstrap)" >&2; exit 1; }
[ "$(id -u)" -eq 0 ] || { echo "make-base-image: debootstrap needs root" >&2; exit 1; }

dir=$(mktemp -d /var/tmp/svr-base.XXXXXX)
trap 'rm -rf "$dir"' EXIT
echo "make-base-image: debootstrap --variant=minbase bookworm from $mirror (a few minutes)" >&2
debootstrap --variant=minbase bookworm "$dir" "$mirror" >"$dir.log" 2>&1 ||
    { tail -n 20 "$dir.log" >&2; echo "make-base-image: debootstrap failed (log: $dir.log)" >&2; exit 1; }
rm -f "$dir.log"
# Smaller image, as Debian's -slim images: no documentation, manual pages or translations, now
# and in what later `apt-get install`s bring (copyright files kept); no package lists or .debs
# (apt-get update refills the lists).
cat >"$dir/etc/dpkg/dpkg.cfg.d/svr-slim" <<'CFG'
path-exclude /usr/share/doc/*
path-include /usr/share/doc/*/copyright
path-exclude /usr/share/man/*
path-exclude /usr/share/info/*
path-exclude /usr/share/locale/*
path-include /usr/share/locale/locale.alias
path-exclude /usr/share/lintian/*
CFG
find "$dir/usr/share/doc" -mindepth 1 ! -type d ! -name copyright -delete 2>/dev/null || true
find "$dir/usr/share/locale" -mindepth 1 -maxdepth 1 ! -name locale.alias -exec rm -rf {} + 2>/dev/null || true
rm -rf "$dir"/usr/share/man/* "$dir"/usr/share/info/* "$dir"/usr/share/lintian/* \
       "$dir"/var/cache/apt/archives/*.deb "$dir"/var/cache/apt/*.bin "$dir"/var/lib/apt/lists/* \
       "$dir"/var/cache/debconf/*-old "$dir"/var/log/*.log "$dir"/var/log/apt/* "$dir"/tmp/* 2>/dev/null || true
tar -C "$dir" -c . | "$docker" import \
    -c 'ENV LANG=C.UTF-8 PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin' \
    -c 'CMD ["/bin/bash"]' - "$image" >/dev/null
echo "make-base-image: imported $image ($("$docker" image inspect -f '{{.Size}}' "$image" | awk '{printf "%.0f MB", $1/1e6}'))" >&2
echo "$image"
