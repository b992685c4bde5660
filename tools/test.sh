#!/usr/bin/env bash
# Sets up and builds (first use), then runs the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
tools/setup.sh
# The whole suite checks every row of docs/validation.md; a partial run
# (arguments for ctest) checks the tables it measured completely.
if [ $# -eq 0 ]; then export QUAKERAIL_VALIDATION_STRICT=1; fi
ctest --test-dir build --output-on-failure -j"$(nproc)" "$@"
