#!/usr/bin/env bash
# Builds the project with AddressSanitizer + UndefinedBehaviorSanitizer (the
# `asan` preset, in build-asan/) and runs the whole test suite under them.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh >/dev/null  # the Debian packages (and a release build)
cmake --preset asan
cmake --build --preset asan -j"$(nproc)"
ctest --preset asan -j"$(nproc)" "$@"
