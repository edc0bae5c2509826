# test_cli.sh: the command line: help, version, exit codes, modes, check, results, init, optimize.
set -euo pipefail
work="$STV_TEST_OUT/cli"
rm -rf "$work"
mkdir -p "$work"
expect() { # expect CODE CMD...: runs CMD, checks its exit code
    local want=$1; shift
    set +e; "$@" > "$work/stdout" 2> "$work/stderr"; local got=$?; set -e
    if [ "$got" != "$want" ]; then
        echo "FAIL: '$*' exited $got, expected $want"; cat "$work/stderr"; exit 1
    fi
}
expect 0 "$STV" --help
grep -q "usage: stv" "$work/stdout"
expect 0 "$STV" --version
grep -qE '^stv [0-9]+\.[0-9]+\.[0-9]+$' "$work/stdout"
expect 2 "$STV"
expect 2 "$STV" frobnicate
expect 2 "$STV" modes --bogus
expect 2 "$STV" report -j 0
expect 2 "$STV" report --size 10x10

echo "modes: the damp table of the thesis case"
expect 0 "$STV" modes
grep -q -- "-0.088855 + 2.046208i" "$work/stdout"
grep -q -- "-0.160795 + 2.750673i" "$work/stdout"
grep -q "0.04338" "$work/stdout"

echo "check: exit 0 on the thesis case, every printed value listed"
expect 0 "$STV" check
for q in "M\[1\]\[1\]" "C\[1\]\[2\]" "K\[2\]\[2\]" "pole 1" "pole 4" "shape ratio"; do
    grep -q "$q" "$work/stdout" || { echo "FAIL: check does not list $q"; exit 1; }
done
grep -q "15 of 15 within tolerance" "$work/stdout"

echo "check: exit 1 when the vehicle drifts from the thesis"
printf '[vehicle]\nmass = 600\n' > "$work/heavier.ini"
expect 1 "$STV" check -c "$work/heavier.ini"
grep -q "FAIL" "$work/stdout"

echo "modes flags odd systems"
printf '[vehicle]\nrear_stiffness = -3000\n' > "$work/unstable.ini"
expect 0 "$STV" modes -c "$work/unstable.ini"
grep -q "UNSTABLE" "$work/stdout"
printf '[vehicle]\nfront_stiffness = 0\n' > "$work/rigid.ini"
expect 0 "$STV" modes -c "$work/rigid.ini"
grep -q "rigid-body" "$work/stdout"

echo "results: results.json with the required keys"
expect 0 "$STV" results -o "$work/r"
/usr/bin/python3 - "$work/r/results.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
for k in ("poles", "natural_frequencies_rad_s", "damping_ratios", "shape_ratios", "peaks",
          "sweeps", "sensitivities", "config", "thesis_check"):
    assert k in d, k
assert len(d["poles"]) == 4 and abs(d["poles"][0][1] - 2.046208) < 1e-6
assert set(d["sweeps"]) == {"mass", "front_stiffness", "front_damping", "absorber_stiffness",
                            "absorber_mass_ratio"}
assert all(len(s["levels"]) == 5 for s in d["sweeps"].values())
assert d["thesis_check"]["pass"] is True
print("  results.json ok")
PY

echo "init: the template runs as a study file"
expect 0 "$STV" init
cp "$work/stdout" "$work/init.ini"
expect 0 "$STV" results -c "$work/init.ini" -o "$work/r2"
cmp <(grep -v config_digest "$work/r/results.json") <(grep -v config_digest "$work/r2/results.json")

echo "optimize: a result with its margins"
printf '[optimize]\nfree = kF, cF\nstarts = 2\nstroke_limit = 0.1\n' > "$work/opt.ini"
expect 0 "$STV" optimize -c "$work/opt.ini"
grep -q "better" "$work/stdout"
grep -q "margin" "$work/stdout"
echo ok
