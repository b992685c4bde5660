#!/usr/bin/env bash
# Study scaling: runs per minute of studies/scaling-benchmark.xml on 1 and 2
# local threads and on 2 MPI ranks, one after the other on this machine, and
# the parallel efficiency (rate on 2 workers / (2 × rate on 1)).
#   tools/bench_study.sh [BUILD_DIR]      (default: build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
q="$build/tools/quakerail"
study=studies/scaling-benchmark.xml
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# OpenMPI refuses to start as root unless told (containers).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rate() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["runs_per_minute"])' "$1/summary.json"; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
"$q" study "$study" --quiet --jobs 1 --out "$out/threads-1" >/dev/null
r1=$(rate "$out/threads-1")
"$q" study "$study" --quiet --jobs 2 --out "$out/threads-2" >/dev/null
r2=$(rate "$out/threads-2")
mpirun -n 2 --oversubscribe "$q" study "$study" --quiet --out "$out/mpi-2" >/dev/null
rm=$(rate "$out/mpi-2")
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "$r1" "$r2" "$rm" <<'PY'
import sys
r1, r2, rm = map(float, sys.argv[1:])
print(f"| workers | runs per minute | speed-up | efficiency |")
print(f"|---|---|---|---|")
print(f"| 1 thread | {r1:.1f} | 1.00 | 100 % |")
print(f"| 2 threads | {r2:.1f} | {r2/r1:.2f} | {50*r2/r1:.0f} % |")
print(f"| 2 MPI ranks | {rm:.1f} | {rm/r1:.2f} | {50*rm/r1:.0f} % |")
PY
