# test_report_hugepages.sh: a report's threads get transparent huge pages under what they
# allocate (src/util/heap.c, docs/performance.md): the rendering threads' framebuffers, readbacks
# and encoder buffers, about 26 MB each at 1600 x 1000. Read from outside, as the largest
# AnonHugePages of the running process. The hints are glibc malloc's (a sanitizer's allocator
# ignores them), so this runs the valgrind tree's plain build (a ctest fixture).
set -uo pipefail
thp=/sys/kernel/mm/transparent_hugepage/enabled
if ! [ -r $thp ] || grep -q '\[never\]' $thp; then
    echo "skipped: this kernel gives no transparent huge pages"
    exit 0
fi
stv="$STV_BUILD_DIR/valgrind-build/stv"
[ -x "$stv" ] || bash "$STV_SOURCE_DIR/tests/zz_build_tree.sh" valgrind > /dev/null
out="$STV_TEST_OUT/hugepages"
rm -rf "$out"
# In-process, with glibc's malloc: the memory a thread's and the main arena hand out after the
# hint is (nearly) all on huge pages -- a pad the compiler dropped, or advice given after a
# block's header was written, left 2 MB stretches of small pages (82-85 % then).
heap="$STV_TEST_OUT/heap_pages"
mkdir -p "$STV_TEST_OUT"
cc -O2 -I"$STV_SOURCE_DIR/include" "$STV_SOURCE_DIR/tests/heap_pages.c" \
    "$STV_SOURCE_DIR/src/util/heap.c" -lpthread -o "$heap" || { echo "FAIL: cannot build heap_pages"; exit 1; }
"$heap" || { echo "FAIL: too little of the arenas on huge pages, or advice outside them"; exit 1; }
# the same in the legacy layout, where the kernel maps below brk
(ulimit -s unlimited && "$heap") || { echo "FAIL: the same with ulimit -s unlimited"; exit 1; }
# the largest AnonHugePages (kB) of a run, sampled every few milliseconds until it ends
largest() {
    "$@" & local pid=$! max=0 kb state
    while state=$(awk '{print $3}' "/proc/$pid/stat" 2> /dev/null) && [[ $state != Z ]]; do
        kb=$(awk '/^AnonHugePages/ {print $2}' "/proc/$pid/smaps_rollup" 2> /dev/null)
        ((${kb:-0} > max)) && max=$kb
        sleep 0.003
    done
    wait "$pid" || { echo "FAIL: $* exited with $?" >&2; echo -1; return; }
    echo "$max"
}
two=$(largest "$stv" report -q -j2 -o "$out/j2")
one=$(largest "$stv" report -q -j1 -o "$out/j1")
echo "largest AnonHugePages: -j2 $two kB, -j1 $one kB"
fail=0
# two renderers of ~26 MB each; most of it, not all, lands on whole 2 MB pages
((two >= 32768)) || { echo "FAIL: -j2 had $two kB on huge pages, expected two renderers' worth"; fail=1; }
((one >= 16384)) || { echo "FAIL: -j1 had $one kB on huge pages, expected one renderer's worth"; fail=1; }
exit $fail
