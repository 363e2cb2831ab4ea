#!/usr/bin/env python3
"""A stand-in Kubernetes API server for offline `kubectl apply --dry-run=client`.

kubectl's client dry run still asks a server which kinds exist (API discovery) and whether each
object exists already. This answers discovery for the kinds docker/k8s/ uses (v1, apps/v1,
networking.k8s.io/v1) and 404 for every object, so kubectl resolves the manifest, computes its
apply as a creation and prints "created (dry run)". No schema (/openapi): run kubectl with
--validate=false. Usage: fake_apiserver.py PORT_FILE   (listens on a free 127.0.0.1 port, writes
it to PORT_FILE, serves until killed).
"""
import json
import sys
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer

VERBS = ["create", "delete", "get", "list", "patch", "update", "watch"]


def res(name, kind, namespaced=True, short=()):
    return {"name": name, "singularName": kind.lower(), "namespaced": namespaced, "kind": kind,
            "verbs": VERBS, "shortNames": list(short)}


GROUPS = {
    "v1": [res("namespaces", "Namespace", False, ["ns"]),
           res("persistentvolumeclaims", "PersistentVolumeClaim", short=["pvc"]),
           res("services", "Service", short=["svc"]), res("configmaps", "ConfigMap", short=["cm"]),
           res("secrets", "Secret"), res("pods", "Pod", short=["po"])],
    "apps/v1": [res("deployments", "Deployment", short=["deploy"])],
    "networking.k8s.io/v1": [res("ingresses", "Ingress", short=["ing"]),
                             res("ingressclasses", "IngressClass", False)],
}


class Handler(BaseHTTPRequestHandler):
    def log_message(self, *args):
        pass

    def send(self, code, body):
        data = json.dumps(body).encode()
        self.send_response(code)
        self.send_header("Content-Type", "application/json")
        self.send_header("Content-Length", str(len(data)))
        self.end_headers()
        self.wfile.write(data)

    def do_GET(self):
        path = self.path.split("?", 1)[0].rstrip("/")
        if path == "/api":
            return self.send(200, {"kind": "APIVersions", "versions": ["v1"],
                                   "serverAddressByClientCIDRs": []})
        if path == "/apis":
            groups = []
            for gv in GROUPS:
                if "/" in gv:
                    g, v = gv.split("/")
                    ver = {"groupVersion": gv, "version": v}
                    groups.append({"name": g, "versions": [ver], "preferredVersion": ver})
            return self.send(200, {"kind": "APIGroupList", "apiVersion": "v1", "groups": groups})
        for gv, resources in GROUPS.items():
            if path == ("/api/" if gv == "v1" else "/apis/") + gv:
                return self.send(200, {"kind": "APIResourceList", "apiVersion": "v1",
                                       "groupVersion": gv, "resources": resources})
        if path == "/version":
            return self.send(200, {"major": "1", "minor": "30", "gitVersion": "v1.30.0-fake"})
        self.send(404, {"kind": "Status", "apiVersion": "v1", "status": "Failure",
                        "reason": "NotFound", "code": 404, "message": "not found"})


def main():
    server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
    with open(sys.argv[1] + ".tmp", "w") as f:
        f.write(str(server.server_address[1]))
    import os
    os.replace(sys.argv[1] + ".tmp", sys.argv[1])
    server.serve_forever()


if __name__ == "__main__":
    main()
