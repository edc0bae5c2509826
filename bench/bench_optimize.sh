#!/usr/bin/env bash
# bench_optimize.sh: `stv optimize` for the thesis case and the MT-07 (median wall of RUNS
# whole-process runs, target <= 1 s each) and the Pareto front of comfort against road holding
# (21 weights, in-process, target <= 5 s each).
# Usage: bench/bench_optimize.sh [BUILD_DIR] [RUNS]   (a Release build, default build; RUNS >= 1, default 5)
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
build="${1:-$here/build}"
runs="${2:-5}"
stv="$build/stv"
mt07="$here/templates/vehicles/yamaha-mt07.ini"
cmake --build "$build" --target stv bench_pareto -j2 > /dev/null
echo "== stv optimize (medians of $runs runs; $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
for case in "thesis|" "MT-07|-c $mt07"; do
    name="${case%%|*}"
    args="${case#*|}"
    t=()
    for _ in $(seq "$runs"); do
        s=$(date +%s%N)
        # shellcheck disable=SC2086
        "$stv" optimize $args > /dev/null
        e=$(date +%s%N)
        t+=($(( (e - s) / 1000000 )))
    done
    m=$(printf '%s\n' "${t[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
    awk -v n="stv optimize, $name (ms)" -v m="$m" 'BEGIN {
        printf "  %-52s %9.1f ms  (target <= 1000 ms)  %s\n", n, m, (m <= 1000 ? "ok" : "MISSED") }'
done
"$build/bench/bench_pareto" "$runs" "$mt07"
