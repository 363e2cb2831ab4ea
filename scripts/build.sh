#!/usr/bin/env bash
# Configures and builds svr into build/ (binaries in build/bin). CUDA is compiled when nvcc is found.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset ci >/dev/null
cmake --build build -j"$(nproc)"
