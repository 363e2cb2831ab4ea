#!/bin/bash
# The svr images' HEALTHCHECK: GET /healthz on $SVR_LISTEN must answer 200 within 4 s.
# Uses bash's /dev/tcp, so the image needs no curl or wget.
listen=${SVR_LISTEN:-127.0.0.1:8080}
host=${listen%:*} port=${listen##*:}
host=${host#[} host=${host%]}
case "$host" in ""|0.0.0.0) host=127.0.0.1 ;; ::) host=::1 ;; esac
exec 3<>"/dev/tcp/$host/$port" || exit 1
printf 'GET /healthz HTTP/1.1\r\nHost: %s\r\nConnection: close\r\n\r\n' "$host" >&3
IFS= read -r -t 4 status <&3 || exit 1
case "$status" in "HTTP/1."?" 200"*) exit 0 ;; esac
echo "healthz: ${status%$'\r'}" >&2
exit 1
