# zz_build_tree.sh fuzz|valgrind|egl: builds the tree test_zz_fuzz, test_zz_valgrind or
# test_zz_egl runs from, as a ctest fixture of its own (zz_build_fuzz, zz_build_valgrind,
# zz_build_egl), so the timed tests time only the fuzzing, the memcheck and the EGL render.
set -euo pipefail
case "${1:-}" in
fuzz)
    clang=$(command -v clang-14 || command -v clang || true)
    [ -n "$clang" ] || { echo "clang not installed: the README's test command installs clang-14" >&2; exit 1; }
    build="$STV_BUILD_DIR/fuzz-build"
    flags=(-DCMAKE_C_COMPILER="$clang" -DSTV_FUZZ=ON)
    targets=(fuzz_template fuzz_config)
    ;;
valgrind)
    build="$STV_BUILD_DIR/valgrind-build"
    flags=(-DSTV_SANITIZE=OFF)
    targets=(stv)
    ;;
egl)
    build="$STV_BUILD_DIR/egl-build"
    flags=(-DSTV_SANITIZE=OFF -DSTV_GL_BACKEND=EGL)
    targets=(stv)
    ;;
*) echo "usage: zz_build_tree.sh fuzz|valgrind|egl" >&2; exit 2 ;;
esac
mkdir -p "$build"
cmake -S "$STV_SOURCE_DIR" -B "$build" "${flags[@]}" -DBUILD_TESTING=OFF \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo > "$build.log" 2>&1 || { cat "$build.log"; exit 1; }
cmake --build "$build" --target "${targets[@]}" -j2 >> "$build.log" 2>&1 || { tail -50 "$build.log"; exit 1; }
echo "built ${targets[*]} in $build"
