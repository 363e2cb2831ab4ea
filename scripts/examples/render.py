#!/usr/bin/env python3
"""A scripted render over svr-server's HTTP API, with the Python standard library only.

    python3 scripts/examples/render.py --url http://127.0.0.1:8080 --dataset cranium -o out.png
    python3 scripts/examples/render.py --dataset cranium --view view.json --format jpeg -o out.jpg
    python3 scripts/examples/render.py --list

The view JSON is the one svr-render takes (docs/PROTOCOL.md); the token, when the server wants
one, comes from SVR_TOKEN (never from the command line, which other users can see). Prints the
frame's statistics as JSON; on an error prints the server's message and exits 1.
"""
import argparse
import json
import os
import sys
import urllib.error
import urllib.request


def call(url, token, body=None):
    """GET (or POST `body` as JSON) and return (bytes, headers); raise RuntimeError on an error."""
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(url, data=data, method="GET" if data is None else "POST")
    if data is not None:
        request.add_header("Content-Type", "application/json")
    if token:
        request.add_header("Authorization", "Bearer " + token)
    try:
        with urllib.request.urlopen(request, timeout=300) as response:
            return response.read(), response.headers
    except urllib.error.HTTPError as e:
        try:
            message = json.loads(e.read()).get("error", e.reason)
        except ValueError:
            message = e.reason
        raise RuntimeError(f"{e.code}: {message}") from None
    except urllib.error.URLError as e:
        raise RuntimeError(f"cannot reach {url}: {e.reason}") from None


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--url", default="http://127.0.0.1:8080", help="the server")
    parser.add_argument("--dataset", help="a name from --list")
    parser.add_argument("--view", help="a view JSON file (camera, transferFunction, ...)")
    parser.add_argument("--size", default="800x600", help="WIDTHxHEIGHT")
    parser.add_argument("--format", choices=["png", "jpeg"], default="png")
    parser.add_argument("--quality", type=int, help="JPEG quality 1..100 (default 95)")
    parser.add_argument("-o", "--output", help="where to write the image")
    parser.add_argument("--list", action="store_true", help="list the datasets and exit")
    args = parser.parse_args()
    base = args.url.rstrip("/")
    token = os.environ.get("SVR_TOKEN", "")
    try:
        if args.list:
            body, _ = call(base + "/api/v1/datasets", token)
            for d in json.loads(body)["datasets"]:
                print(d["name"], "x".join(map(str, d.get("dims", []))), d.get("kind", ""))
            return 0
        if not args.dataset or not args.output:
            parser.error("--dataset and -o are required (or --list)")
        view = {}
        if args.view:
            with open(args.view) as f:
                view = json.load(f)
        width, height = (int(v) for v in args.size.lower().split("x"))
        view.setdefault("size", [width, height])
        request = dict(view, dataset=args.dataset, format=args.format)
        if args.quality is not None:
            request["quality"] = args.quality
        image, headers = call(base + "/api/v1/render", token, request)
    except (RuntimeError, OSError, ValueError) as e:
        print(f"render.py: {e}", file=sys.stderr)
        return 1
    with open(args.output, "wb") as f:
        f.write(image)
    print(headers.get("X-Svr-Stats", "{}"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
