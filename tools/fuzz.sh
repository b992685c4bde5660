#!/usr/bin/env bash
# Builds the libFuzzer targets of the input readers (clang, AddressSanitizer +
# UBSan, in build-fuzz/) and runs each for SECONDS seconds (default 60), one
# after the other, on a corpus seeded from scenes/, tests/data/, meshes/,
# tests/fuzz/seeds/ and, when QUAKERAIL_REFERENCE_DATA names a directory of
# reference data (profiles/, ground-motion/), those files too
# (docs/robustness.md "Fuzzing").
# Crashes, leaks and hangs are saved as build-fuzz/artifacts/<target>/crash-*
# (and make the script fail).
#
#   tools/fuzz.sh [SECONDS] [TARGET...]     targets: units scene profile record mesh
#   tools/fuzz.sh --replay [TARGET...]      run the saved corpus once, no fuzzing
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=${QUAKERAIL_FUZZ_BUILD:-$root/build-fuzz}

replay=0
if [[ "${1:-}" == "--replay" ]]; then replay=1; shift; fi
seconds=60
if [[ "${1:-}" =~ ^[0-9]+$ ]]; then seconds=$1; shift; fi
targets=("$@")
[[ ${#targets[@]} -gt 0 ]] || targets=(units scene profile record mesh)

CC=clang CXX=clang++ cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DQUAKERAIL_FUZZ=ON \
  -DQUAKERAIL_BUILD_TESTS=OFF -DQUAKERAIL_BUILD_BENCHMARKS=OFF >/dev/null
nice cmake --build "$build" -j"${QUAKERAIL_JOBS:-$(nproc)}" --target $(printf 'fuzz_%s ' "${targets[@]}")

# The seed corpus: every input the project already has of each kind, and the
# reference data named by QUAKERAIL_REFERENCE_DATA if any; a missing file is
# skipped (seed copies only files that exist).
reference=${QUAKERAIL_REFERENCE_DATA:-$root/no-reference-data}
seed() {  # seed TARGET FILE... (mesh inputs get their extension byte in front)
  local target=$1; shift
  local dir="$build/corpus/$target"
  mkdir -p "$dir"
  for f in "$@"; do
    [[ -f "$f" ]] || continue
    cp "$f" "$dir/seed-$(basename "$f")"
  done
}
seed units tests/fuzz/seeds/units/*
seed scene tests/fuzz/seeds/scene/* scenes/*.xml scenes/vehicles/*.xml tests/data/bad/*.xml
seed profile tests/fuzz/seeds/profile/* "$reference"/profiles/*
seed record tests/fuzz/seeds/record/* tests/data/bad/*.dat "$reference"/ground-motion/*
seed mesh tests/fuzz/seeds/mesh/*
for f in meshes/*.obj tests/data/bad/*.obj; do
  mkdir -p "$build/corpus/mesh"
  { printf '\0'; cat "$f"; } > "$build/corpus/mesh/seed-$(basename "$f")"
done

export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
export LSAN_OPTIONS=${LSAN_OPTIONS:-suppressions=$root/tools/sanitizers/lsan-fuzz.supp}
# Unit expressions are short; files are kept under 64 KiB so that each run stays fast.
max_len() { [[ $1 == units ]] && echo 256 || echo 65536; }
status=0
for target in "${targets[@]}"; do
  corpus="$build/corpus/$target"
  artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  log="$build/fuzz_$target.log"
  if [[ $replay -eq 1 ]]; then
    args=(-runs=0)
  else
    args=(-max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len="$(max_len "$target")" -print_final_stats=1)
    [[ -f "tests/fuzz/$target.dict" ]] && args+=(-dict="tests/fuzz/$target.dict")
  fi
  echo "== fuzz_$target: $( [[ $replay -eq 1 ]] && echo replay || echo "$seconds s" ), corpus $(ls "$corpus" | wc -l) files"
  if ! nice "$build/tests/fuzz/fuzz_$target" "${args[@]}" -artifact_prefix="$artifacts/" "$corpus" >"$log" 2>&1; then
    echo "   FAILED: see $log and $artifacts/"
    status=1
  fi
  grep -E '^stat::number_of_executed_units|^stat::peak_rss_mb|Done [0-9]+ runs' "$log" | sed 's/^/   /' || true
  echo "   corpus now $(ls "$corpus" | wc -l) files, $(du -sk "$corpus" | cut -f1) KiB"
done
exit $status
