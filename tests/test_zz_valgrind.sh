# test_zz_valgrind.sh: valgrind memcheck on an end-to-end `stv report` (a plain, unsanitized
# build of its own): 0 errors and 0 bytes definitely lost. Mesa's own context leaks are
# suppressed by src/plot/osmesa.supp (allocations made inside libOSMesa only).
set -euo pipefail
command -v valgrind > /dev/null || { echo "valgrind not installed (the README's test command installs it)" >&2; exit 1; }
build="$STV_BUILD_DIR/valgrind-build"
mkdir -p "$build"
cmake -S "$STV_SOURCE_DIR" -B "$build" -DSTV_SANITIZE=OFF -DBUILD_TESTING=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" --target stv -j2 >> "$build.log" 2>&1 || { tail -40 "$build.log"; exit 1; }
out="$STV_TEST_OUT/valgrind"
rm -rf "$out"
log="$STV_TEST_OUT/valgrind.log"
# Small figures and one thread keep the run to a couple of minutes; every code path still runs.
valgrind --error-exitcode=99 --leak-check=full --errors-for-leak-kinds=definite \
    --suppressions="$STV_SOURCE_DIR/src/plot/osmesa.supp" \
    "$build/stv" report -q -j1 --size 400x250 -o "$out" > "$log" 2>&1 || {
    grep -A20 "ERROR SUMMARY\|definitely lost in\|Invalid\|uninitialised" "$log" | head -80; exit 1; }
grep -E "ERROR SUMMARY|definitely lost" "$log"
grep -q "ERROR SUMMARY: 0 errors" "$log"
test -f "$out/report.html"
echo ok
