#!/usr/bin/env bash
# k8s_manifest_test: `kubectl apply --dry-run=client` of docker/k8s/, offline. kubectl's client
# dry run still asks a server for API discovery, so a stand-in server (fake_apiserver.py, loopback)
# answers that; schemas are not served (--validate=false: a real cluster validates them). Then the
# parsed objects (kubectl --local) are checked for what the deployment relies on: one GPU per pod,
# /healthz probes, the datasets mounted read-only, ingress-nginx with the session-id hash and long
# stream timeouts. Exit 77 (skipped) when kubectl or python3 is missing.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
here=$root/tests/deploy
kubectl=${KUBECTL:-$(command -v kubectl || true)}
[ -n "$kubectl" ] || { echo "k8s_manifest_test: SKIP: kubectl is not installed (Debian: kubernetes-client)" >&2; exit 77; }
command -v python3 >/dev/null || { echo "k8s_manifest_test: SKIP: python3 is missing" >&2; exit 77; }
fail() { echo "k8s_manifest_test: FAIL: $*" >&2; exit 1; }

work=$(mktemp -d)
api=""
trap '[ -n "$api" ] && kill "$api" 2>/dev/null; rm -rf "$work"' EXIT
printf 'apiVersion: v1\nkind: Config\nclusters: []\ncontexts: []\nusers: []\n' >"$work/kubeconfig"
export KUBECONFIG=$work/kubeconfig   # never the user's cluster

python3 "$here/fake_apiserver.py" "$work/port" &
api=$!
for _ in $(seq 1 100); do [ -s "$work/port" ] && break; sleep 0.1; done
[ -s "$work/port" ] || fail "the stand-in API server did not start"
server=http://127.0.0.1:$(cat "$work/port")

out=$("$kubectl" apply --dry-run=client --validate=false --cache-dir="$work/cache" \
          --server="$server" --request-timeout=10s -f "$root/docker/k8s/" 2>&1) ||
    fail "kubectl apply --dry-run=client: $out"
echo "$out"
for obj in deployment.apps/svr service/svr ingress.networking.k8s.io/svr; do
    grep -q "^$obj created (dry run)" <<<"$out" || fail "no '$obj created (dry run)' in kubectl's output"
done

"$kubectl" label --local --dry-run=client -o json -f "$root/docker/k8s/" svr-check=1 >"$work/objects.json" ||
    fail "kubectl could not parse docker/k8s/"
python3 - "$work/objects.json" <<'PY' || fail "docker/k8s/ lacks what the deployment needs (above)"
import json, sys
text, objs, at = open(sys.argv[1]).read(), [], 0
decoder = json.JSONDecoder()
while text[at:].strip():  # one JSON document per object (or one List)
    at += len(text[at:]) - len(text[at:].lstrip())
    doc, at = decoder.raw_decode(text, at)
    objs += doc["items"] if doc.get("kind") == "List" else [doc]
by_kind = {}
for o in objs:
    by_kind.setdefault(o["kind"], []).append(o)
errors = []
def need(cond, what):
    if not cond:
        errors.append(what)
deps = by_kind.get("Deployment", [])
need(len(deps) == 1, "one Deployment")
for d in deps:
    pod = d["spec"]["template"]["spec"]
    c = pod["containers"][0]
    need(str(c.get("resources", {}).get("limits", {}).get("nvidia.com/gpu")) == "1", "nvidia.com/gpu: 1 per pod")
    for p in ("readinessProbe", "livenessProbe"):
        need(c.get(p, {}).get("httpGet", {}).get("path") == "/healthz", p + " on /healthz")
    mounts = {m["name"]: m for m in c.get("volumeMounts", [])}
    data = [m for m in mounts.values() if m.get("mountPath") == "/data"]
    need(data and data[0].get("readOnly") is True, "/data mounted readOnly")
    need(pod.get("securityContext", {}).get("runAsNonRoot") is True, "runAsNonRoot")
    need(d["spec"]["selector"]["matchLabels"].items() <= d["spec"]["template"]["metadata"]["labels"].items(),
         "the selector matches the pod labels")
svcs = by_kind.get("Service", [])
need(len(svcs) == 1, "one Service")
ings = by_kind.get("Ingress", [])
need(len(ings) == 1, "one Ingress")
for i in ings:
    a = i["metadata"].get("annotations", {})
    need(i["spec"].get("ingressClassName") == "nginx", "ingressClassName nginx")
    need(a.get("nginx.ingress.kubernetes.io/upstream-hash-by") == "$arg_session", "upstream-hash-by $arg_session")
    for t in ("proxy-read-timeout", "proxy-send-timeout"):
        need(int(a.get("nginx.ingress.kubernetes.io/" + t, "0")) >= 3600, t + " >= 3600")
    need(a.get("nginx.ingress.kubernetes.io/proxy-buffering") == "off", "proxy-buffering off")
    backends = [p["backend"]["service"]["name"] for r in i["spec"]["rules"] for p in r["http"]["paths"]]
    need(all(b in [s["metadata"]["name"] for s in svcs] for b in backends), "the Ingress routes to the Service")
for e in errors:
    print("k8s_manifest_test: missing:", e, file=sys.stderr)
sys.exit(1 if errors else 0)
PY
echo "k8s_manifest_test: PASS ($("$kubectl" version --client 2>/dev/null | head -n1))"
