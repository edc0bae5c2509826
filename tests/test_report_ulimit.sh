# test_report_ulimit.sh: under a low address-space limit (ulimit -v) `stv report` ends with exit 0,
# or with exit 1 and a message saying what it could not get -- never a crash, a hang or a
# temporary folder left behind. (llvmpipe segfaults in its context creation, aborts when LLVM's
# JIT gets no memory and waits for ever for raster threads it could not start; stv refuses up
# front instead.) Under a data limit (ulimit -d) a small report still works. A sanitized stv
# cannot start under ulimit -v at all (its shadow memory is
# terabytes of address space), so this runs the valgrind tree's plain build (a ctest fixture).
set -uo pipefail
work="$STV_TEST_OUT/ulimit"
rm -rf "$work"
mkdir -p "$work"
starts() { (ulimit -v 2000000 && "$1" --version) > /dev/null 2>&1; }
stv=$STV
if ! starts "$stv"; then
    stv="$STV_BUILD_DIR/valgrind-build/stv"
    if ! [ -x "$stv" ] || ! starts "$stv"; then
        echo "skipped: $STV does not start under ulimit -v (sanitized) and there is no plain build"
        exit 0
    fi
fi
fail=0
bad() { printf 'FAIL: %s\n' "$*"; fail=1; }
no_temps() { ! ls -a "$1" | grep -q '^\.[^.].*\.\(tmp\|old\)-'; }
worked=0 refused=0
# From too little to load libLLVM, through the edge where a second context or its shaders would
# not fit, to enough; raster threads off (stv's default) and on (LP_NUM_THREADS=2: the deadlock).
for run in 200:1: 330:2: 350:2: 380:2: 350:1: 700:2: 420:2:2 560:2:2 900:2:2; do
    IFS=: read -r mb j lp <<< "$run"
    rm -rf "$work/out"
    (
        ulimit -v $((mb * 1024))
        [ -n "$lp" ] && export LP_NUM_THREADS=$lp
        exec timeout 60 "$stv" report -q -j"$j" --size 400x250 -o "$work/out"
    ) > /dev/null 2> "$work/err"
    rc=$?
    what="ulimit -v ${mb} MB, -j$j${lp:+, LP_NUM_THREADS=$lp}"
    no_temps "$work" || bad "$what: temporary folder left behind"
    case $rc in
    0)
        [ -f "$work/out/report.html" ] || bad "$what: exit 0 without report.html"
        worked=$((worked + 1))
        ;;
    1)
        grep -q "gl: \|memory" "$work/err" || bad "$what: exit 1, unclear: $(head -c 300 "$work/err")"
        refused=$((refused + 1))
        ;;
    124) bad "$what: still running after 60 s" ;;
    *) bad "$what: exit $rc: $(head -c 300 "$work/err")" ;;
    esac
done
# Under a data limit (ulimit -d) malloc keeps its defaults (src/util/heap.c): memory kept or
# grown ahead for huge pages would leave no room to map the GL library (seen: exit 1 at -j4
# under 200 MB, which a report at this size needs far less than).
for j in 2 4; do
    rm -rf "$work/out"
    (ulimit -d 200000 && exec timeout 60 "$stv" report -q -j"$j" --size 400x250 -o "$work/out") \
        > /dev/null 2> "$work/err" || bad "ulimit -d 200000 KiB, -j$j: exit $?: $(head -c 300 "$work/err")"
    no_temps "$work" || bad "ulimit -d, -j$j: temporary folder left behind"
done
echo "$worked runs worked, $refused were refused with a message"
[ $worked -gt 0 ] || bad "no run worked, even at 700 MB"
[ $refused -gt 0 ] || bad "no run was refused, even at 200 MB"
[ $fail -eq 0 ] && echo ok
exit $fail
