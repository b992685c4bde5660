#!/usr/bin/env bash
# Study scaling: runs per minute of studies/scaling-benchmark.xml (16 runs) on
# 1 and 2 local threads and on 2 MPI ranks, one after the other on this
# machine, and the parallel efficiency (rate on 2 workers / (2 × rate on 1)).
# The three are run in turn ROUNDS times (default 3) and the best rate of each
# is kept: on a shared machine other load only ever slows a round down. CPU
# seconds per run (user + system, from /usr/bin/time, mpirun included) show
# the cost of the work itself, which the wall clock hides when the machine is
# shared.
#   tools/bench_study.sh [BUILD_DIR] [ROUNDS]      (default: build 3)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
rounds=${2:-3}
q="$build/tools/quakerail"
study=studies/scaling-benchmark.xml
runs=16
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# OpenMPI refuses to start as root unless told (containers).
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
rate() { python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["runs_per_minute"])' "$1/summary.json"; }
cpu() { python3 -c 'import sys; u, s = open(sys.argv[1]).read().split(); print((float(u) + float(s)) / int(sys.argv[2]))' "$1" "$runs"; }
echo "load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
names=(threads-1 threads-2 mpi-2)
declare -A best_rate best_cpu
for round in $(seq "$rounds"); do
  rm -rf "${out:?}"/*
  line="round $round:"
  for name in "${names[@]}"; do
    case $name in
      threads-1) command=("$q" study "$study" --quiet --jobs 1 --out "$out/$name") ;;
      threads-2) command=("$q" study "$study" --quiet --jobs 2 --out "$out/$name") ;;
      mpi-2) command=(mpirun -n 2 --oversubscribe "$q" study "$study" --quiet --out "$out/$name") ;;
    esac
    /usr/bin/time -f "%U %S" -o "$out/$name.time" "${command[@]}" >/dev/null
    r=$(rate "$out/$name"); c=$(cpu "$out/$name.time" )
    line="$line $name $r runs/min ($c CPU s/run);"
    if python3 -c 'import sys; sys.exit(0 if float(sys.argv[1]) > float(sys.argv[2]) else 1)' "$r" "${best_rate[$name]:-0}"; then
      best_rate[$name]=$r; best_cpu[$name]=$c
    fi
  done
  echo "$line"
done
echo "load average after: $(cut -d' ' -f1-3 /proc/loadavg)"
python3 - "${best_rate[threads-1]}" "${best_rate[threads-2]}" "${best_rate[mpi-2]}" \
          "${best_cpu[threads-1]}" "${best_cpu[threads-2]}" "${best_cpu[mpi-2]}" <<'PY'
import sys
r1, r2, rm, c1, c2, cm = map(float, sys.argv[1:])
print("| workers | runs per minute (best round) | speed-up | efficiency | CPU s per run |")
print("|---|---|---|---|---|")
print(f"| 1 thread | {r1:.1f} | 1.00 | 100 % | {c1:.3f} |")
print(f"| 2 threads | {r2:.1f} | {r2/r1:.2f} | {50*r2/r1:.0f} % | {c2:.3f} |")
print(f"| 2 MPI ranks | {rm:.1f} | {rm/r1:.2f} | {50*rm/r1:.0f} % | {cm:.3f} |")
PY
