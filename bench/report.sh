#!/usr/bin/env bash
# report.sh: every target of the speed work against its number, stv beside
# matplotlib in the same run. Medians of RUNS whole-process runs (default 7).
# Usage: bench/report.sh [BUILD_DIR] [RUNS]   (BUILD_DIR: a Release build, default build)
set -euo pipefail
build=${1:-build}
runs=${2:-7}
(( runs >= 5 )) || { echo "report.sh: at least 5 runs" >&2; exit 2; }
cmake --build "$build" --target stv bench_report bench_figures -j2 > /dev/null
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# median wall time in ms of a command run $runs times (output discarded)
# (hyperfine, when installed, times the process alone; the shell's own clock
# adds the fork and two `date` processes, ~5 ms, to every run)
wall() {
    if command -v hyperfine > /dev/null; then
        local j
        j=$(mktemp)
        hyperfine -N -w 1 -r "$runs" -i --export-json "$j" -- "$(printf '%q ' "$@")" > /dev/null 2>&1
        python3 -c 'import json,sys; print(round(1000 * json.load(open(sys.argv[1]))["results"][0]["median"], 1))' "$j"
        rm -f "$j"
        return
    fi
    local t=() s e
    for _ in $(seq "$runs"); do
        s=$(date +%s%N); "$@" > /dev/null 2>&1 || true; e=$(date +%s%N)
        t+=($(( (e - s) / 1000000 )))
    done
    printf '%s\n' "${t[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}'
}
# target line: name, measured, target, unit, direction (le: measured <= target)
verdict() {
    awk -v n="$1" -v m="$2" -v t="$3" -v u="$4" 'BEGIN {
        printf "  %-52s %9.1f %-3s (target <= %s %s)  %s\n", n, m, u, t, u, (m <= t ? "ok" : "MISSED") }'
}

echo "== stv speed targets (medians of $runs whole-process runs; $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg))"
"$build/bench/bench_report" "$runs" 1 "$out/j1" > "$out/j1.txt"
"$build/bench/bench_report" "$runs" 2 "$out/j2" > "$out/j2.txt"
cat "$out/j2.txt" | grep -v '^machine'
# stage by stage on one renderer (one core): where a figure's time goes
LP_NUM_THREADS=0 "$build/bench/bench_figures" "$runs" | grep -v '^renderer'
# from the summary lines (older bench_report builds print no machine line)
num=$(awk '/numerics/ && /total/ {for (i = 1; i < NF; i++) if ($i == "numerics") print $(i + 1)}' "$out/j2.txt")
perfig=$(awk '/figures [0-9]+x/ {for (i = 1; i < NF; i++) if ($(i + 1) ~ /^figures/) n = $i}
    /render/ && /encode/ {for (i = 1; i < NF; i++) {if ($i == "[render") r = $(i + 1); if ($i == "encode") e = $(i + 1)}}
    END {printf "%.2f", n ? (r + e) / n : 0}' "$out/j1.txt")

cli=$(wall "$build/stv" report -q -j2 -o "$out/cli")
lp0=$(LP_NUM_THREADS=0 wall "$build/stv" report -q -j2 -o "$out/cli0")
lp2=$(LP_NUM_THREADS=2 wall "$build/stv" report -q -j2 -o "$out/cli2")
n=$(ls "$out/cli/data" | wc -l)
py=${PYTHON:-/usr/bin/python3}
m=""
if "$py" -c 'import matplotlib' 2> /dev/null; then
    mpl=()
    for _ in $(seq "$runs"); do
        mpl+=($("$py" "$(dirname "$0")/matplotlib_figures.py" "$out/cli/data" "$out/mpl" 1600 1000))
    done
    m=$(printf '%s\n' "${mpl[@]}" | sort -n | awk '{a[NR]=$1} END {print a[int((NR+1)/2)]}')
fi
png_kb=$(du -cb "$out"/cli/figures/*.png | awk 'END {print $1}')
png_n=$(ls "$out"/cli/figures/*.png | wc -l)
mpl_kb=$(du -cb "$out"/mpl/*.png 2> /dev/null | awk 'END {print $1}' || true)
mpl_n=$(ls "$out"/mpl/*.png 2> /dev/null | wc -l || true)

verdict "stv report -j2, thesis case (ms)" "$cli" 400 ms
if [[ -n $m ]]; then
    awk -v a="$cli" -v b="$m" -v n="$n" 'BEGIN {
        printf "  %-52s %9.1f x   (target >= 20 x)  %s\n", "matplotlib (" n " figures from the CSVs) / stv report", b / a, (b / a >= 20 ? "ok" : "MISSED")
        printf "  %-52s %9d ms\n", "  matplotlib, one process, import included", b }'
else
    echo "  matplotlib / stv report: not measured ($py has no matplotlib; PYTHON=... to pick one)"
fi
verdict "render + encode per figure, one core (ms)" "$perfig" 8 ms
awk -v s="$png_kb" -v n="$png_n" -v ms="${mpl_kb:-0}" -v mn="${mpl_n:-0}" 'BEGIN {
    k = s / n / 1000; mk = mn ? ms / mn / 1000 : 0
    printf "  %-52s %9.1f KB  (target <= 75 KB)  %s\n", "PNG mean size (" n " figures)", k, (k <= 75 ? "ok" : "MISSED")
    if (mn) printf "  %-52s %9.1f KB  (ratio stv / matplotlib %.2f)\n", "  matplotlib PNG mean size", mk, k / mk }'
verdict "numerics of the whole study (ms, in-process)" "$num" 20 ms
for c in "--version" "modes" "check" "results -o $out/res"; do
    # shellcheck disable=SC2086
    verdict "stv ${c%% -o*} (ms)" "$(wall "$build/stv" $c)" 20 ms
done
verdict "stv optimize (ms)" "$(wall "$build/stv" optimize)" 1000 ms
echo "  llvmpipe threads at -j2: LP_NUM_THREADS=0 ${lp0} ms, LP_NUM_THREADS=2 ${lp2} ms (default: ${cli} ms)"
# Page faults cost ~8 us each on the VMs this runs on (docs/performance.md): the count says
# whether the huge-page hints took (GNU time's minor faults; skipped without it).
if [ -x /usr/bin/time ]; then
    faults=$(/usr/bin/time -f %R "$build/stv" report -q -j2 -o "$out/faults" 2>&1 > /dev/null | tail -1)
    echo "  page faults of one stv report -j2: $faults (huge pages: $(cat /sys/kernel/mm/transparent_hugepage/enabled 2> /dev/null || echo unknown))"
fi
