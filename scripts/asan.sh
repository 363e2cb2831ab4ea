#!/usr/bin/env bash
# The whole test suite under AddressSanitizer and UndefinedBehaviorSanitizer (preset asan,
# build-asan/): every unit and integration test, the server tests against an instrumented
# svr-server, the load test and the clients; leaks checked (Berkeley DB's offset-linked
# environment suppressed, tests/support/lsan.supp). Not in the test command (it doubles the
# build); run it before a release: scripts/asan.sh [ctest arguments, e.g. -R Stream]
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset asan >/dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=0:strict_string_checks=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
export LSAN_OPTIONS="suppressions=$PWD/tests/support/lsan.supp"
export SVR_PROGRESS=0
# svr-client's window under Xvfb: SDL's OpenGL renderer loads Mesa's software GL driver and
# unloads it before the leak check, which then finds 112 bytes in a module it cannot name, so
# no suppression can match them. SDL's software renderer draws the same frame (the test compares
# the window's pixels) without loading GL, so every leak left is one LeakSanitizer can name.
export SDL_RENDER_DRIVER=software SDL_FRAMEBUFFER_ACCELERATION=0
# The browser, Docker and hostile-network tests measure the same binaries from outside; the
# GPU tests skip themselves without a GPU.
ctest --test-dir build-asan --output-on-failure -j"$(nproc)" --timeout 900 -LE "web|deploy|faults" "$@"
