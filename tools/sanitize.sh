#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (the
# `asan` preset, in build-asan/) and runs the whole test suite under them.
# The renderer runs on Mesa's softpipe there: llvmpipe's JIT frees with the
# wrong deallocator inside libLLVM, and OSMesa keeps a few blocks until exit
# (tools/sanitizers/lsan.supp) — neither is quakerail's code.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null  # the Debian packages (and a release build)
cmake --preset asan
cmake --build --preset asan -j"$(nproc)"
ctest --preset asan -j"$(nproc)" "$@"
