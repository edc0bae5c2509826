# test_zz_egl.sh: the EGL context backend (-DSTV_GL_BACKEND=EGL, a tree of its own built by the
# zz_build_egl fixture) renders the same figures as the default OSMesa backend, byte for byte:
# both drive Mesa's llvmpipe, and everything above the context seam is the same code.
set -euo pipefail
build="$STV_BUILD_DIR/egl-build"
[ -x "$build/stv" ] || bash "$STV_SOURCE_DIR/tests/zz_build_tree.sh" egl
out="$STV_TEST_OUT/egl"
rm -rf "$out"
mkdir -p "$out"
# Springs (lines), the half-car schematic (shapes), the pole map (markers), an FRF and the road
# spectra (log axes, bands): every kind of primitive.
figs=1,4,6,11,42
"$build/stv" report -q -j2 --size 640x400 --figures "$figs" -o "$out/egl"
"$STV_BUILD_DIR/stv" report -q -j2 --size 640x400 --figures "$figs" -o "$out/osmesa"
n=$(ls "$out/egl/figures" | wc -l)
[ "$n" -ge 5 ] || { echo "EGL build wrote $n figures" >&2; exit 1; }
diff -r "$out/egl/figures" "$out/osmesa/figures"
echo "ok: $n figures identical from EGL and OSMesa"
