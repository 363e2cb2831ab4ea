#!/usr/bin/env bash
# The deployment of docker/compose.yaml without Docker: N svr-servers on loopback and Debian's
# nginx in front of them with docker/nginx.conf (its marked lines rewritten for the ports used),
# TLS with a self-signed certificate. Runs until Ctrl-C or SIGTERM, then stops everything.
#
#   docker/run-local.sh --data DIR [--servers 3] [--port 8080] [--tls-port 8443]
#                       [--server-port 8081] [--work DIR] [--bin DIR] [--web DIR]
#                       [-- ARGS for every svr-server]
#
# --port, --tls-port 0: free ports are picked; --server-port 0: each server picks its own.
# The work folder (default a new one under /tmp) holds nginx.conf, tls/, the logs (nginx.log,
# server-N.log) and state.env, written once everything answers:
#   PORT=.. TLS_PORT=.. NGINX_PID=.. SERVER_NAMES=(..) SERVER_PORTS=(..) SERVER_PIDS=(..)
# so a test can kill one server (kill -9 "${SERVER_PIDS[1]}"). The line "ready http://..."
# on stdout says it is up.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/.." && pwd)
servers=3 port=8080 tls_port=8443 first_server_port=8081 work="" data="" bin="$root/build/bin"
web="$root/web"
extra=()
while [ $# -gt 0 ]; do
    case "$1" in
    --servers) servers=$2; shift 2 ;;
    --port) port=$2; shift 2 ;;
    --tls-port) tls_port=$2; shift 2 ;;
    --server-port) first_server_port=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --data) data=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --web) web=$2; shift 2 ;;
    --) shift; extra=("$@"); break ;;
    -h | --help) sed -n '2,16p' "$0"; exit 0 ;;
    *) echo "run-local: unknown option '$1' (see --help)" >&2; exit 2 ;;
    esac
done
die() { echo "run-local: $*" >&2; exit 1; }
[ -n "$data" ] || die "--data DIR is required (a folder of datasets, as svr-server --data takes)"
[ -d "$data" ] || die "--data '$data' is not a folder"
[[ "$servers" =~ ^[1-9][0-9]?$ ]] || die "--servers must be 1..99"
for p in "$port" "$tls_port" "$first_server_port"; do
    [[ "$p" =~ ^[0-9]+$ ]] && [ "$p" -le 65535 ] || die "a port must be 0..65535 (got '$p')"
done
[ -x "$bin/svr-server" ] || die "no $bin/svr-server: build first (scripts/build.sh) or give --bin DIR"
command -v nginx >/dev/null || [ -x /usr/sbin/nginx ] || die "nginx is missing: apt-get install nginx-light"
nginx_bin=$(command -v nginx || echo /usr/sbin/nginx)
[ -n "$work" ] || work=$(mktemp -d /tmp/svr-local.XXXXXX)
mkdir -p "$work"
work=$(cd "$work" && pwd)

pids=()
stop_all() {
    trap - EXIT INT TERM
    for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
    for pid in "${pids[@]}"; do wait "$pid" 2>/dev/null || true; done
}
trap stop_all EXIT
trap 'exit 0' INT TERM

# A port nothing listens on (bash's /dev/tcp: a refused connection means free), below the
# kernel's ephemeral range: a port that some connection holds as its source refuses a connect,
# so it looks free, but cannot be bound.
free_port() {
    local p lo=32768 hi
    read -r lo hi </proc/sys/net/ipv4/ip_local_port_range 2>/dev/null || true
    local base=10000 span=$((lo - 10000))
    [ "$span" -ge 1000 ] || { base=$((hi + 1)); span=$((65535 - hi)); }
    for _ in $(seq 1 200); do
        p=$((base + (RANDOM * 32768 + RANDOM) % span))
        if ! (exec 3<>"/dev/tcp/127.0.0.1/$p") 2>/dev/null; then echo "$p"; return 0; fi
    done
    die "no free port found"
}

"$here/make-cert.sh" "$work/tls"
# shellcheck source=../scripts/lib/server.sh
source "$root/scripts/lib/server.sh"

names=() ports=()
for i in $(seq 0 $((servers - 1))); do
    name="svr-$((i + 1))"
    listen=0
    [ "$first_server_port" -ne 0 ] && listen=$((first_server_port + i))
    start_server "$bin" "$work/server-$((i + 1)).out" "$work/server-$((i + 1)).log" \
        --data "$data" --web "$web" --listen "127.0.0.1:$listen" --name "$name" \
        --trusted-proxy 127.0.0.1 ${extra[@]+"${extra[@]}"} || die "$name did not start"
    pids+=("$server_pid")
    names+=("$name")
    ports+=("$server_port") # the port it bound (set by start_server)
done

# nginx.conf with this run's ports: the marked lines of docker/nginx.conf rewritten.
write_conf() {
    local servers_block="" p
    for p in "${ports[@]}"; do
        servers_block+="        server 127.0.0.1:$p max_fails=1 fail_timeout=10s; # svr:server\n"
    done
    awk -v http="$1" -v https="$2" -v block="$servers_block" '
        /# svr:server/ { if (!done[NR_UP]++) printf "%s", block; next }
        /# svr:listen-https/ { print "        listen 127.0.0.1:" https " ssl;"; next }
        /# svr:listen-http/ { print "        listen 127.0.0.1:" http ";"; next }
        /^ *upstream / { NR_UP++ }
        { print }' "$here/nginx.conf" >"$work/nginx.conf"
}

nginx_pid=""
for attempt in 1 2 3 4 5; do
    http=$port https=$tls_port
    [ "$port" -eq 0 ] && http=$(free_port)
    [ "$tls_port" -eq 0 ] && https=$(free_port)
    write_conf "$http" "$https"
    "$nginx_bin" -p "$work" -c "$work/nginx.conf" -e stderr -g 'daemon off;' \
        >"$work/nginx-access.log" 2>"$work/nginx.log" &
    nginx_pid=$!
    # Up when both ports answer and nginx reported no bind failure: it keeps the ports it did
    # bind while it retries a taken one (and then gives up), and a taken port answers for
    # whoever holds it.
    up=""
    for _ in $(seq 1 50); do
        kill -0 "$nginx_pid" 2>/dev/null || break
        answer=""
        (exec 3<>"/dev/tcp/127.0.0.1/$http") 2>/dev/null &&
            (exec 3<>"/dev/tcp/127.0.0.1/$https") 2>/dev/null && answer=1
        # The log is read after the probes, so a failure logged while they ran is seen.
        if grep -q 'bind() to' "$work/nginx.log" 2>/dev/null; then
            kill "$nginx_pid" 2>/dev/null || true
            break
        fi
        if [ -n "$answer" ]; then up=1; break; fi
        sleep 0.1
    done
    if [ -n "$up" ]; then break; fi
    wait "$nginx_pid" 2>/dev/null || true
    nginx_pid=""
    # A fixed port that is taken will not free itself; a picked one may have been raced.
    if [ "$port" -ne 0 ] && [ "$tls_port" -ne 0 ]; then break; fi
done
[ -n "$nginx_pid" ] || die "nginx did not start: $(tail -3 "$work/nginx.log")"
pids+=("$nginx_pid")

{
    echo "PORT=$http"
    echo "TLS_PORT=$https"
    echo "NGINX_PID=$nginx_pid"
    echo "SERVER_NAMES=(${names[*]})"
    echo "SERVER_PORTS=(${ports[*]})"
    echo "SERVER_PIDS=(${pids[*]:0:$servers})"
} >"$work/state.env"
echo "ready http://127.0.0.1:$http/ https://127.0.0.1:$https/ ($servers servers: ${ports[*]}; work $work)"
echo "open http://127.0.0.1:$http/ in a browser (or https://127.0.0.1:$https/, a self-signed certificate); Ctrl-C stops"
# Until a signal; a server that dies stays dead (a test kills one on purpose), nginx passes it over.
wait "$nginx_pid" || true
