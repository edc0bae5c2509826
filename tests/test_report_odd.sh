# test_report_odd.sh: physically odd but valid vehicles get a whole report, flagged, never a crash:
# zero front spring, negative stiffness, zero damping, over-damped, repeated poles, no absorber.
set -euo pipefail
work="$STV_TEST_OUT/odd"
rm -rf "$work"
mkdir -p "$work"
run() { # run NAME EXPECTED-TEXT INI-BODY
    local name=$1 expect=$2
    printf '%b' "$3" > "$work/$name.ini"
    "$STV" report -q -j2 --size 400x250 -c "$work/$name.ini" -o "$work/$name" || {
        echo "FAIL: $name: exit $?"; exit 1; }
    local n
    n=$(ls "$work/$name/figures" | grep -c '\.png$')
    [ "$n" -ge 41 ] || { echo "FAIL: $name: $n figures"; exit 1; }
    grep -q "$expect" "$work/$name/report.html" || { echo "FAIL: $name: report does not say '$expect'"; exit 1; }
    tidy -errors -q "$work/$name/report.html"
    /usr/bin/python3 -c "import json,sys; json.load(open(sys.argv[1]))" "$work/$name/results.json"
    echo "  $name: report written, flagged ($expect)"
}
run rigid "rigid-body mode" '[vehicle]\nfront_stiffness = 0\n'
run unstable "is unstable" '[vehicle]\nrear_stiffness = -3000\n'
run undamped "undamped in at least one mode" '[vehicle]\nfront_damping = 0\nrear_damping = 0\n'
run overdamped "over-damped in at least one mode" '[vehicle]\nfront_damping = 20000\nrear_damping = 20000\n'
run repeated "repeated poles" '[vehicle]\nmass = 500\npitch_inertia = 720\ncg_to_front = 1.2\ncg_to_rear = 1.2\nfront_stiffness = 10000\nrear_stiffness = 10000\nfront_damping = 300\nrear_damping = 300\n'
run no_absorber "no absorber" '[absorber]\nmass_ratio = 0\n'
echo ok
