#!/usr/bin/env bash
# report.sh: the full-report benchmark, stv beside matplotlib in the same run.
# Usage: bench/report.sh [BUILD_DIR] [RUNS]   (BUILD_DIR: a Release build, default build)
# Prints stv's median wall time (and its split) and matplotlib's median for the
# same 41 figures at the same size, and their ratio.
set -euo pipefail
build=${1:-build}
runs=${2:-7}
cmake --build "$build" --target stv bench_report -j2 > /dev/null
out=$(mktemp -d)
"$build/bench/bench_report" "$runs" 2 "$out/stv" | tee "$out/stv.txt"
# Whole-process wall time of the command a user runs, too.
times=()
for _ in $(seq "$runs"); do
    s=$(date +%s%N); "$build/stv" report -q -j2 -o "$out/cli"; e=$(date +%s%N)
    times+=($(( (e - s) / 1000000 )))
done
cli=$(printf '%s\n' "${times[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
echo "stv report -j2 (whole process): median ${cli} ms of ${runs}"
mpl=()
for _ in $(seq "$runs"); do
    mpl+=($(/usr/bin/python3 "$(dirname "$0")/matplotlib_figures.py" "$out/cli/data" "$out/mpl" 1600 1000))
done
m=$(printf '%s\n' "${mpl[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
n=$(ls "$out/cli/data" | wc -l)
echo "matplotlib (Agg, one process, the same $n figures from their CSVs, 1600x1000, import included): median ${m} ms of ${runs}"
awk -v a="$cli" -v b="$m" 'BEGIN { printf "ratio matplotlib / stv: %.1fx\n", b / a }'
rm -rf "$out"
