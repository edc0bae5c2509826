# test_report_e2e.sh: `stv report` end to end: every output checked, twice for identical bytes,
# tidy on the HTML, and headless Chromium showing the figures.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/browser.sh"
PY=/usr/bin/python3
work="$STV_TEST_OUT/e2e"
rm -rf "$work"
mkdir -p "$work"

"$STV" report -q -j2 -o "$work/a"
"$STV" report -q -j2 -o "$work/b"
echo "two runs: comparing every byte"
diff -r "$work/a" "$work/b"

"$PY" "$here/e2e_check.py" "$work/a" 1600 1000

echo "results.json equals what stv results writes"
"$STV" results -o "$work/r"
cmp "$work/r/results.json" "$work/a/results.json"

echo "tidy -errors"
tidy -errors -q "$work/a/report.html"

echo "a smaller size is honoured"
"$STV" report -q -j2 --size 800x500 -o "$work/small"
"$PY" "$here/e2e_check.py" "$work/small" 800 500

echo "--embed writes one self-contained page"
"$STV" report -q -j2 --size 400x250 --embed -o "$work/embed"
grep -q 'src="data:image/png;base64,' "$work/embed/report.html"
# an inlined figure is not linked a second time (`! cmd` would not stop set -e)
if grep -q 'class="full-size"' "$work/embed/report.html"; then echo "FAIL: embed links"; exit 1; fi
! grep -q 'src="figures/' "$work/embed/report.html" || { echo "$0:$LINENO: matched what must not be there" >&2; exit 1; }

echo "--baseline: the same results give an empty drift table and exit 0"
"$STV" report -q -j2 --size 400x250 -o "$work/nightly" --baseline "$work/a/results.json"
grep -qi "drift" "$work/nightly/report.html"
[ -s "$work/nightly/drift.json" ]
echo "--baseline: a number that moved beyond the tolerance gives exit 3 and shows in the table"
"$PY" - "$work/a/results.json" "$work/moved.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
d["poles"][0][1] *= 1.001
json.dump(d, open(sys.argv[2], "w"), indent=1)
PY
set +e
CI=true "$STV" report -j2 --size 400x250 -o "$work/nightly" --baseline "$work/moved.json" \
    --junit="$work/junit.xml" > "$work/drift.out" 2> "$work/drift.err"
rc=$?
set -e
[ $rc -eq 3 ] || { echo "exit $rc, expected 3"; exit 1; }
echo "CI=true: a plain progress line per stage on stderr, nothing on stdout"
[ ! -s "$work/drift.out" ]
for stage in "config: the built-in thesis case" "study: " "figures 1/" "html: report.html" "commit: "; do
    grep -q "^stv: $stage" "$work/drift.err" || { echo "no '$stage' line"; cat "$work/drift.err"; exit 1; }
done
nfig=$(ls "$work/nightly/figures" | wc -l)
grep -q "^stv: figures $nfig/$nfig: " "$work/drift.err"
! grep -q $'\r' "$work/drift.err" || { echo "$0:$LINENO: matched what must not be there" >&2; exit 1; }
"$PY" - "$work/junit.xml" <<'PY'
import sys, xml.etree.ElementTree as ET
root = ET.parse(sys.argv[1]).getroot()
cases = root.findall("./testsuite/testcase")
failed = [c.get("name") for c in cases if c.find("failure") is not None]
assert failed == ["no drift against the baseline"], failed
assert int(root.get("failures")) == 1 and int(root.get("tests")) == len(cases), root.attrib
PY
grep -q "DRIFT" "$work/drift.err"
grep -q "poles\[0\]\[1\]" "$work/nightly/report.html"

echo "headless Chromium loads every figure"
# Every <img> of DIR/report.html loaded in Chromium, and at least MIN of them.
all_loaded() {
    stv_probe_page "$1/report.html" "$1/probe.html"
    local probe n loaded
    probe=$(stv_probe_result "$1/probe.html")
    echo "  $probe"
    n=$(printf '%s' "$probe" | sed -n 's/.*images=\([0-9]*\).*/\1/p')
    loaded=$(printf '%s' "$probe" | sed -n 's/.*loaded=\([0-9]*\).*/\1/p')
    [ "${n:-0}" -ge "$2" ] && [ "$n" = "$loaded" ]
}
all_loaded "$work/a" 41

echo "[stability]: the benchmark bicycle's section, figures 50-53 and results.json keys"
"$STV" report -q -j2 --size 800x500 -c "$STV_SOURCE_DIR/templates/vehicles/benchmark-bicycle.ini" -o "$work/stab"
"$PY" "$here/e2e_check.py" "$work/stab" 800 500
for f in fig50-stability-eigenvalues fig51-stability-root-locus fig52-stability-trail fig53-stability-steer-axis-tilt; do
    [ -f "$work/stab/figures/$f.png" ] && [ -f "$work/stab/data/$f.csv" ] || { echo "$f missing"; exit 1; }
    grep -q "figures/$f.png" "$work/stab/report.html"
done
grep -q '<section id="stability">' "$work/stab/report.html"
grep -q "knife-edge tyres" "$work/stab/report.html"
grep -q "wobble" "$work/stab/report.html"
! grep -q 'id="stability"' "$work/a/report.html" || { echo "$0:$LINENO: matched what must not be there" >&2; exit 1; }
! ls "$work/a/figures" | grep -q stability || { echo "$0:$LINENO: matched what must not be there" >&2; exit 1; }
"$PY" - "$work/stab/results.json" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["stability"]
assert abs(s["weave_speed_m_s"] - 4.29238253634111) < 1e-12, s["weave_speed_m_s"]
assert abs(s["capsize_speed_m_s"] - 6.02426201538837) < 1e-12, s["capsize_speed_m_s"]
assert set(s["matrices"]) == {"M", "C1", "K0", "K2"}
assert all(len(s["at_speeds"][i]["eigenvalues"]) == 4 for i in range(len(s["at_speeds"])))
PY
tidy -errors -q "$work/stab/report.html"
all_loaded "$work/stab" 45

echo "and a screenshot shows them: bounce green and pitch blue pixels on the page"
stv_chromium --window-size=1280,6000 --screenshot="$work/shot.png" "file://$work/a/report.html" >/dev/null
"$PY" - "$work/shot.png" <<'PY'
import sys
from PIL import Image
img = Image.open(sys.argv[1]).convert("RGB")
def near(c, ref, tol=40):
    return all(abs(a - b) <= tol for a, b in zip(c, ref))
cols = img.getcolors(img.width * img.height)
green = sum(n for n, c in cols if near(c, (0x2c, 0xa0, 0x2c)))
blue = sum(n for n, c in cols if near(c, (0x1f, 0x77, 0xb4)))
print(f"  screenshot {img.size}: {green} green, {blue} blue pixels")
sys.exit(0 if green > 500 and blue > 500 else 1)
PY
echo ok
