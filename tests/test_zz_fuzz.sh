# test_zz_fuzz.sh: builds the libFuzzer targets with clang and runs each for STV_FUZZ_SECONDS
# (default 60) from the committed seed corpus; any crash, leak or timeout fails the test.
set -euo pipefail
seconds=${STV_FUZZ_SECONDS:-60}
clang=$(command -v clang-14 || command -v clang || true)
if [ -z "$clang" ]; then
    echo "clang not installed: the README's test command installs clang-14" >&2
    exit 1
fi
build="$STV_BUILD_DIR/fuzz-build"
mkdir -p "$build"
cmake -S "$STV_SOURCE_DIR" -B "$build" -DCMAKE_C_COMPILER="$clang" -DSTV_FUZZ=ON \
    -DBUILD_TESTING=OFF -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" --target fuzz_template fuzz_config -j2 >> "$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }
for target in template config; do
    # New inputs go to a scratch folder, not into the committed seeds.
    scratch=$(mktemp -d)
    cp -r "$STV_SOURCE_DIR/fuzz/corpus/$target/." "$scratch/"
    echo "fuzz_$target: ${seconds}s"
    (cd "$scratch" && "$build/fuzz/fuzz_$target" -max_total_time="$seconds" -timeout=10 \
        -rss_limit_mb=2048 -print_final_stats=1 "$scratch" 2> "$scratch.log") || {
        tail -40 "$scratch.log"; rm -rf "$scratch"; exit 1; }
    grep -E "stat::number_of_executed_units|Done [0-9]+ runs" "$scratch.log" || true
    rm -rf "$scratch" "$scratch.log"
done
echo ok
