# test_compare_e2e.sh: `stv compare` end to end: the thesis case against a copy with a stiffer
# front spring (the one input that differs, the first mode's shift against an independent root
# of the characteristic polynomial, the ranking, tidy, the figures), the thesis against the
# MT-07 (2-DOF against 4-DOF with tyres), and bad input that leaves an earlier DIR untouched.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/browser.sh"
PY=/usr/bin/python3
work="$STV_TEST_OUT/compare"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "$0: FAIL: $*" >&2; exit 1; }

"$STV" init "$work/thesis.ini"
# The [vehicle] key only (a later section has a front_stiffness too).
sed '0,/^front_stiffness = .*/s//front_stiffness = 1300/' "$work/thesis.ini" > "$work/stiff.ini"
[ "$(diff "$work/thesis.ini" "$work/stiff.ini" | grep -c '^>')" -eq 1 ] || fail "sed changed more than one line"

echo "thesis against a stiffer front spring"
CI=true "$STV" compare "$work/thesis.ini" "$work/stiff.ini" -o "$work/a" -j2 --size=400x250 \
    > "$work/a.out" 2> "$work/a.err"
[ ! -s "$work/a.out" ] || fail "stdout not empty"
for stage in "config: $work/thesis.ini" "config: $work/stiff.ini" "study of the base" \
    "study of the proposal" "figures 1/" "html: compare.html" "commit: "; do
    grep -q "^stv: $stage" "$work/a.err" || { cat "$work/a.err"; fail "no '$stage' progress line"; }
done
for f in compare.html compare.json .stv-report figures/cmp01-frequency-response.png \
    figures/cmp02-poles.png figures/cmp03-ride.png data/cmp01-frequency-response.csv \
    data/cmp02-poles.csv data/cmp03-ride.csv; do
    [ -s "$work/a/$f" ] || fail "$f missing"
done
# No [stability] in either file: no stability figure, and the page says so in one line.
[ ! -e "$work/a/figures/cmp04-stability.png" ] || fail "a stability figure without [stability]"
grep -q "Figure 4 (stability) is not drawn" "$work/a/compare.html" || fail "no line for figure 4"

echo "tidy -errors"
tidy -errors -q "$work/a/compare.html"

"$PY" - "$work/thesis.ini" "$work/stiff.ini" "$work/a" <<'PY'
import configparser, html.parser, json, struct, sys
import numpy as np

base_ini, prop_ini, out = sys.argv[1:4]
c = json.load(open(out + "/compare.json"))

# 1. The inputs that differ: exactly the one key the test changed, with both values.
keys = [i["key"] for i in c["inputs"]]
assert keys == ["vehicle.front_stiffness"], keys
i = c["inputs"][0]
assert i["base"] == 1062.846 and i["proposal"] == 1300 and i["unit"] == "N/m", i
assert abs(i["delta"] - 237.154) < 1e-9 and abs(i["relative"] - 237.154 / 1062.846) < 1e-12, i

# 2. The first mode's natural frequency |s| from the roots of det(M s² + C s + K) = 0 of the
# bounce/pitch model written out here from the study files (numpy, not stv's modal code).
def first_mode(path):
    p = configparser.ConfigParser(inline_comment_prefixes=(";",), comment_prefixes=(";",))
    p.read(path)
    v = {k: float(x) for k, x in p["vehicle"].items() if k != "name"}
    m, I, a, b = v["mass"], v["pitch_inertia"], v["cg_to_front"], v["cg_to_rear"]
    def mat(f, r):
        return np.array([[f + r, -a * f + b * r], [-a * f + b * r, a * a * f + b * b * r]])
    M = np.diag([m, I])
    K = mat(v["front_stiffness"], v["rear_stiffness"])
    C = mat(v["front_damping"], v["rear_damping"])
    # det of the 2x2 polynomial matrix P(s) = M s² + C s + K, as a quartic in s.
    P = [[np.poly1d([M[r][k], C[r][k], K[r][k]]) for k in range(2)] for r in range(2)]
    det = P[0][0] * P[1][1] - P[0][1] * P[1][0]
    s = [z for z in det.roots if z.imag > 0]
    return min(abs(z) for z in s)

w0, w1 = first_mode(base_ini), first_mode(prop_ini)
rows = {r["key"]: r for r in c["results"]}
r = rows["mode1-f"]
assert r["unit"] == "rad/s", r
assert abs(r["base"] - w0) < 1e-9 * w0 and abs(r["proposal"] - w1) < 1e-9 * w1, (r, w0, w1)
assert w1 > w0 and abs(r["delta"] - (w1 - w0)) < 1e-9 * w0, (r, w1 - w0)
assert abs(r["relative"] - (w1 - w0) / w0) < 1e-9, r
# A stiffer front spring raises the first mode by less than the spring's own square root
# (the rear spring and the mass are unchanged): 0 < Δ% < √(1300/1062.846) − 1.
assert 0 < r["relative"] < (1300 / 1062.846) ** 0.5 - 1, r

# 3. Ranked by |Δ%|: ranks 1..n over the changed rows, numbers first in decreasing |Δ%|.
ranked = sorted((x for x in c["results"] if x["rank"] is not None), key=lambda x: x["rank"])
assert [x["rank"] for x in ranked] == list(range(1, len(ranked) + 1)), ranked
assert all(x["changed"] for x in ranked) and not any(
    x["changed"] for x in c["results"] if x["rank"] is None)
sizes = [abs(x["relative"]) if x["relative"] is not None else -1 for x in ranked]
assert sizes == sorted(sizes, reverse=True), sizes
assert sizes[0] > 0 and len(ranked) >= 5, ranked
# The rear static sag depends on the rear spring alone: unchanged, not ranked.
assert rows["sag-rear"]["changed"] is False and rows["sag-rear"]["delta"] == 0, rows["sag-rear"]

# 4. The page: the input table names that one key; the ranked table lists the same keys in
# the same order as compare.json's ranks.
class Tables(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.tables, self.cur, self.cell = {}, None, None
    def handle_starttag(self, tag, attrs):
        a = dict(attrs)
        if tag == "table":
            self.cur = self.tables.setdefault(a.get("id"), [])
        elif tag == "tr" and self.cur is not None:
            self.cur.append([])
        elif tag in ("td", "th") and self.cur is not None:
            self.cell = ""
    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None and self.cur:
            self.cur[-1].append(self.cell.strip())
            self.cell = None
        elif tag == "table":
            self.cur = None
    def handle_data(self, d):
        if self.cell is not None:
            self.cell += d

t = Tables()
t.feed(open(out + "/compare.html", encoding="utf-8").read())
inputs = t.tables["input-differences"][1:]
assert [row[0] for row in inputs] == ["[vehicle] front_stiffness"], inputs
assert inputs[0][2] == "1062.846" and inputs[0][3] == "1300", inputs
page_ranked = [row[0] for row in t.tables["ranked-changes"][1:]]
want = ["%d. %s" % (x["rank"], x["label"]) for x in ranked]
assert page_ranked == want, (page_ranked, want)

# 5. The figures are PNGs of the size asked for.
for f in ("cmp01-frequency-response", "cmp02-poles", "cmp03-ride"):
    head = open("%s/figures/%s.png" % (out, f), "rb").read(24)
    assert head[:8] == b"\x89PNG\r\n\x1a\n" and struct.unpack(">II", head[16:24]) == (400, 250), f
print("compare: inputs, first mode, ranking, page and figures checked")
PY

echo "the same inputs give the same bytes"
"$STV" compare -q "$work/thesis.ini" "$work/stiff.ini" -o "$work/b" -j1 --size=400x250
diff -r "$work/a" "$work/b"

echo "--format=svg,pdf: vector figures linked from the page, no PNG"
"$STV" compare -q "$work/thesis.ini" "$work/stiff.ini" -o "$work/vec" -j2 --size=400x250 \
    --format=svg,pdf
for f in cmp01-frequency-response cmp02-poles cmp03-ride; do
    [ -s "$work/vec/figures/$f.svg" ] && [ -s "$work/vec/figures/$f.pdf" ] || fail "$f: no SVG/PDF"
    [ ! -e "$work/vec/figures/$f.png" ] || fail "$f: a PNG without png in --format"
    grep -q "href=\"figures/$f.pdf\"" "$work/vec/compare.html" || fail "$f.pdf not linked"
done
tidy -errors -q "$work/vec/compare.html"

echo "a base in Hz: frequencies compared in the base's unit"
sed 's/^unit = rad\/s/unit = Hz/' "$work/thesis.ini" > "$work/hz.ini"
"$STV" compare -q "$work/hz.ini" "$work/stiff.ini" -o "$work/hz" -j2 --size=400x250
"$PY" - "$work/a/compare.json" "$work/hz/compare.json" <<'PY'
import json, math, sys
rad, hz = ({r["key"]: r for r in json.load(open(f))["results"]} for f in sys.argv[1:3])
a, b = rad["mode1-f"], hz["mode1-f"]
assert b["unit"] == "Hz" and abs(b["base"] * 2 * math.pi - a["base"]) < 1e-12 * a["base"], b
assert abs(b["proposal"] * 2 * math.pi - a["proposal"]) < 1e-12 * a["proposal"], b
assert abs(b["relative"] - a["relative"]) < 1e-12, (a, b)
PY

echo "headless Chromium loads every figure"
stv_probe_page "$work/a/compare.html" "$work/a/probe.html"
probe=$(stv_probe_result "$work/a/probe.html")
echo "  $probe"
case "$probe" in *'data-probe="images=3 loaded=3 stray=0"'*) ;; *) fail "probe: $probe" ;; esac
case "$probe" in *data-alert*) fail "alert() was called" ;; esac
rm -f "$work/a/probe.html"

echo "thesis (2-DOF) against the MT-07 (4-DOF with tyres, [stability])"
"$STV" compare -q "$work/thesis.ini" "$STV_SOURCE_DIR/templates/vehicles/yamaha-mt07.ini" \
    -o "$work/mt07" -j2 --size=400x250
tidy -errors -q "$work/mt07/compare.html"
[ -s "$work/mt07/figures/cmp04-stability.png" ] || fail "no stability figure with [stability]"
"$PY" - "$work/mt07" <<'PY'
import json, sys
c = json.load(open(sys.argv[1] + "/compare.json"))
rows = {r["key"]: r for r in c["results"]}
# Wheel hop: modes 3 and 4 only on the proposal's side; the base side is null ("—" on the page).
for k in ("mode3-f", "mode4-f", "weave-speed"):
    assert rows[k]["base"] is None and isinstance(rows[k]["proposal"], float), rows[k]
    assert rows[k]["delta"] is None and rows[k]["changed"] and rows[k]["rank"] is not None, rows[k]
keys = {i["key"] for i in c["inputs"]}
assert {"vehicle.front_unsprung_mass", "vehicle.mass", "stability.trail"} <= keys, keys
page = open(sys.argv[1] + "/compare.html", encoding="utf-8").read()
assert "wheel hop frequency" in page and "rear wheel hop" in page
print("compare: 2-DOF against 4-DOF checked")
PY

echo "bad input in the second file: file:line: key: ..., exit 2, the earlier DIR untouched"
printf '[vehicle]\nmass = -3\n' > "$work/bad.ini"
before=$(cd "$work/a" && find . -type f -exec sha256sum {} + | sort)
set +e
"$STV" compare "$work/thesis.ini" "$work/bad.ini" -o "$work/a" > /dev/null 2> "$work/bad.err"
rc=$?
set -e
[ $rc -eq 2 ] || fail "bad input: exit $rc, expected 2"
grep -q "^$work/bad.ini:2: mass: " "$work/bad.err" || { cat "$work/bad.err"; fail "message"; }
after=$(cd "$work/a" && find . -type f -exec sha256sum {} + | sort)
[ "$before" = "$after" ] || fail "DIR changed after bad input"
ls -a "$work" | grep -q '\.a\.tmp-' && fail "a temporary folder was left"

echo "usage errors exit 2"
for args in "$work/thesis.ini -o $work/u" "$work/thesis.ini $work/stiff.ini" \
    "$work/thesis.ini $work/stiff.ini $work/stiff.ini -o $work/u" \
    "$work/thesis.ini $work/stiff.ini -c $work/stiff.ini -o $work/u"; do
    set +e
    # shellcheck disable=SC2086
    "$STV" compare $args > /dev/null 2>&1
    rc=$?
    set -e
    [ $rc -eq 2 ] || fail "stv compare $args: exit $rc, expected 2"
done
[ ! -e "$work/u" ] || fail "a usage error wrote $work/u"

echo "a folder stv did not write is refused, untouched"
mkdir -p "$work/mine" && echo keep > "$work/mine/notes.txt"
set +e
"$STV" compare -q "$work/thesis.ini" "$work/stiff.ini" -o "$work/mine" --size=400x250 2> "$work/mine.err"
rc=$?
set -e
[ $rc -eq 2 ] || fail "foreign folder: exit $rc, expected 2"
grep -q "not replacing it" "$work/mine.err" || fail "no refusal message"
[ "$(cat "$work/mine/notes.txt")" = keep ] || fail "foreign folder changed"

echo "--help"
"$STV" compare --help > "$work/help"
grep -q "^usage: stv compare .* BASE.ini PROPOSAL.ini" "$work/help"
grep -q "stv compare thesis.ini stiffer.ini -o cmp" "$work/help"
echo "ok"
