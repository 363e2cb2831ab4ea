#!/usr/bin/env bash
# compose_config_test: docker/compose.yaml is valid for docker-compose (Debian's 1.29), every
# service runs on the host network (never Docker's default bridge) and there are three render
# servers and nginx. Needs no Docker daemon. Exit 77 (skipped) when docker-compose is missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
compose=$(command -v docker-compose || true)
[ -n "$compose" ] || { echo "compose_config_test: SKIP: docker-compose is not installed (apt-get install docker-compose)" >&2; exit 77; }
fail() { echo "compose_config_test: FAIL: $*" >&2; exit 1; }
file=$root/docker/compose.yaml

"$compose" -f "$file" config -q || fail "docker-compose -f docker/compose.yaml config rejected it"
services=$("$compose" -f "$file" config --services | sort | tr '\n' ' ')
[ "$services" = "nginx svr1 svr2 svr3 " ] || fail "services are '$services', expected nginx svr1 svr2 svr3"
config=$("$compose" -f "$file" config)
hosts=$(grep -c '^    network_mode: host$' <<<"$config" || true)
[ "$hosts" = 4 ] || fail "$hosts of 4 services have network_mode: host"
! grep -Eq '^ *(networks|ports):' <<<"$config" || fail "compose.yaml declares networks or ports (host networking only)"
for p in 8081 8082 8083; do
    grep -q "SVR_LISTEN: 127.0.0.1:$p" <<<"$config" || fail "no server listens on 127.0.0.1:$p"
done
echo "compose_config_test: PASS ($("$compose" version --short 2>/dev/null || true); services: $services)"
