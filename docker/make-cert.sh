#!/usr/bin/env bash
# A self-signed certificate for nginx's TLS (https:// and wss://) on this machine: DIR/cert.pem
# and DIR/key.pem for 127.0.0.1 and localhost, valid 30 days. For tests and trials; a real
# deployment puts its own certificate there.
# Usage: docker/make-cert.sh [DIR]   (default docker/tls; kept when both files exist)
set -euo pipefail
dir=${1:-"$(dirname "$0")/tls"}
mkdir -p "$dir"
if [ -s "$dir/cert.pem" ] && [ -s "$dir/key.pem" ]; then exit 0; fi
command -v openssl >/dev/null || { echo "make-cert: openssl is missing (apt-get install openssl)" >&2; exit 1; }
openssl req -x509 -newkey rsa:2048 -nodes -days 30 -subj "/CN=svr-local" \
    -addext "subjectAltName=IP:127.0.0.1,DNS:localhost" \
    -keyout "$dir/key.pem" -out "$dir/cert.pem" 2>/dev/null
chmod 600 "$dir/key.pem"
echo "make-cert: wrote $dir/cert.pem and $dir/key.pem (self-signed)" >&2
