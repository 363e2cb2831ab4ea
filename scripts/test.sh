#!/usr/bin/env bash
# Installs what is missing, builds, and runs every test (ctest + GoogleTest).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh test
scripts/build.sh
scripts/fetch-samples.sh data/samples   # the atlas and CT tests use the real samples
scripts/tsan.sh                         # the concurrent tests under ThreadSanitizer first,
                                        # so ctest's summary closes the run
tests/fuzz/run.sh --seconds 30          # every fuzz target for 30 s (clang, ASan + UBSan)
# playwright-core for the viewer's tests (tests/web), when missing or older than the lock file
if [ ! -f tests/web/node_modules/.package-lock.json ] ||
   [ tests/web/package-lock.json -nt tests/web/node_modules/.package-lock.json ]; then
    npm ci --prefix tests/web --no-audit --no-fund --loglevel=error >/dev/null
fi
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
