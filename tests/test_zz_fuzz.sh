# test_zz_fuzz.sh: runs each libFuzzer target (built by the zz_build_fuzz fixture,
# tests/zz_build_tree.sh) for STV_FUZZ_SECONDS (default 30) from the committed seed corpus; any
# crash, leak or timeout fails the test.
set -euo pipefail
seconds=${STV_FUZZ_SECONDS:-30}
build="$STV_BUILD_DIR/fuzz-build"
[ -x "$build/fuzz/fuzz_config" ] || bash "$STV_SOURCE_DIR/tests/zz_build_tree.sh" fuzz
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
