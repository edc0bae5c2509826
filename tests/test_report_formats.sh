# test_report_formats.sh: --format png,svg,pdf and [report] dpi end to end: every subset
# writes exactly its files and links them; reruns are the same bytes; the PDF embeds its
# fonts and holds its text; the SVG parses and holds its text as <text>; both, rasterized,
# look like the PNG (docs/output-formats.md states the bounds); dpi reaches the pHYs and
# the page size; a bad dpi or format is refused.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
source "$here/browser.sh"
PY=/usr/bin/python3
CHECK="$here/vector_check.py"
work="$STV_TEST_OUT/formats"
rm -rf "$work"
mkdir -p "$work"
fail() { echo "FAIL: $*" >&2; exit 1; }
for tool in pdffonts pdftotext pdfinfo pdftocairo; do
    command -v $tool >/dev/null || fail "$tool missing (poppler-utils, in the README's test install line)"
done

echo "every subset of png,svg,pdf writes exactly its files, and the report links them"
for set in png svg pdf png,svg png,pdf svg,pdf png,svg,pdf; do
    out="$work/s-${set//,/-}"
    "$STV" report -q -j2 --size 400x250 --figures 6,11 --format "$set" -o "$out"
    for ext in png svg pdf; do
        n=$(find "$out/figures" -name "*.$ext" | wc -l)
        if [[ ",$set," == *",$ext,"* ]]; then want=2; else want=0; fi
        [ "$n" = "$want" ] || fail "--format $set: $n .$ext files, want $want"
    done
    link=$( (grep -o '<a href="figures/fig11-amplitude-bounce.\(svg\|pdf\)">' "$out/report.html" || true) | wc -l)
    want=$(( $([[ $set == *svg* ]] && echo 1 || echo 0) + $([[ $set == *pdf* ]] && echo 1 || echo 0) ))
    [ "$link" = "$want" ] || fail "--format $set: $link vector links to fig 11, want $want"
    # the report shows the PNG, else the SVG; a PDF alone is linked, not shown
    img=$(grep -o '<img src="figures/fig11-amplitude-bounce\.[a-z]*"' "$out/report.html" || true)
    case $set in
    *png*) [ "$img" = '<img src="figures/fig11-amplitude-bounce.png"' ] ;;
    *svg*) [ "$img" = '<img src="figures/fig11-amplitude-bounce.svg"' ] ;;
    *) [ -z "$img" ] ;;
    esac || fail "--format $set: report image '$img'"
done
echo "the default report (png) has no vector links: its HTML is as before"
if grep -q '">SVG</a>\|">PDF</a>' "$work/s-png/report.html"; then fail "png-only report links vectors"; fi
echo "the PNG is the same bytes whether vectors are written beside it or not"
for f in "$work"/s-png/figures/*.png; do cmp "$f" "$work/s-png-svg-pdf/figures/$(basename "$f")"; done

echo "full size, all three, twice: the same bytes"
"$STV" report -q -j2 --figures 6,11,45 --format png,svg,pdf -o "$work/a"
"$STV" report -q -j2 --figures 6,11,45 --format png,svg,pdf -o "$work/b"
diff -r "$work/a" "$work/b"
echo "a folder holding SVGs and PDFs is stv's: a run replaces it"
"$STV" report -q -j2 --figures 6,11,45 --format png,svg,pdf -o "$work/b"
diff -r "$work/a" "$work/b"

fig=fig11-amplitude-bounce
title="Figure 11: Amplitude in Bounce Mode"
echo "PDF: fonts embedded, text selectable, page as the PNG prints"
for f in "$work"/a/figures/*.pdf; do
    pdffonts "$f" | tail -n +3 | awk -v f="$f" '$0 !~ / yes +yes +yes / { print f ": " $0; bad = 1 } END { exit bad }' \
        || fail "a font of $f is not embedded (pdffonts: emb sub uni)"
    [ "$(pdffonts "$f" | tail -n +3 | wc -l)" -ge 1 ] || fail "$f has no font"
done
pdftotext "$work/a/figures/$fig.pdf" - | grep -qF "$title" || fail "PDF text lacks the title"
pdftotext "$work/a/figures/$fig.pdf" - | grep -qF "ω [rad/s]" || fail "PDF text lacks the x label"
pdfinfo "$work/a/figures/$fig.pdf" | grep -q "^Page size: *576 x 360 pts" || fail "PDF page is not 8 x 5 in at 200 dpi"
if grep -aq CreationDate "$work/a/figures/$fig.pdf"; then fail "PDF carries a creation date"; fi

echo "SVG: parses, text as <text>, page as the PNG prints"
for f in "$work"/a/figures/*.svg; do
    t=$(grep -o '<title>[^<]*' "$f" | head -1 | cut -c8-)
    "$PY" "$CHECK" svg "$f" 1600 1000 200 "$t"
done

echo "they look like the PNG: rasterized at the PNG's size, PSNR over 4 x 4 pixel blocks"
for f in fig06-poles $fig fig45-comfort-vs-speed; do
    pdftocairo -r 200 -png -singlefile "$work/a/figures/$f.pdf" "$work/pdf-$f"
    "$PY" "$CHECK" psnr "$work/a/figures/$f.png" "$work/pdf-$f.png" 30 || fail "$f.pdf does not look like its PNG"
    printf '<!doctype html><body style="margin:0"><img src="a/figures/%s.svg" style="display:block;width:1600px;height:1000px"></body>' \
        "$f" > "$work/svg-$f.html"
    stv_chromium --hide-scrollbars --window-size=1600,1000 --screenshot="$work/svg-$f.png" "file://$work/svg-$f.html"
    "$PY" "$CHECK" psnr "$work/a/figures/$f.png" "$work/svg-$f.png" 40 || fail "$f.svg does not look like its PNG"
done
echo "the bound tells figures apart: another figure's PNG is far below it"
if "$PY" "$CHECK" psnr "$work/a/figures/fig06-poles.png" "$work/pdf-$fig.png" 30; then fail "bound too loose"; fi

echo "[report] dpi: the PNG's pHYs and the vector page size"
"$PY" "$CHECK" phys "$work/a/figures/$fig.png" 200
printf '[report]\ndpi = 300\nformat = png, pdf, svg\n' > "$work/dpi.ini"
"$STV" report -q -j2 -c "$work/dpi.ini" --figures 11 -o "$work/dpi"
"$PY" "$CHECK" phys "$work/dpi/figures/$fig.png" 300
pdfinfo "$work/dpi/figures/$fig.pdf" | grep -q "^Page size: *384 x 240 pts" || fail "PDF page at 300 dpi"
"$PY" "$CHECK" svg "$work/dpi/figures/$fig.svg" 1600 1000 300 "$title"

echo "a bad dpi or format: file:line: key, exit 2, the folder untouched"
for bad in "dpi = 5" "dpi = 2.5" "format = png,gif" "format = svg,svg" "format ="; do
    printf '[report]\n%s\n' "$bad" > "$work/bad.ini"
    set +e
    msg=$("$STV" report -q -c "$work/bad.ini" -o "$work/dpi" 2>&1)
    rc=$?
    set -e
    [ $rc = 2 ] || fail "'$bad': exit $rc"
    echo "$msg" | grep -q "bad.ini:2: ${bad%% *}: " || fail "'$bad': $msg"
done
set +e
"$STV" report -q --format tiff -o "$work/dpi" 2>/dev/null
rc=$?
set -e
[ $rc = 2 ] || fail "--format tiff: exit $rc"
"$PY" "$CHECK" phys "$work/dpi/figures/$fig.png" 300 >/dev/null # untouched
echo "ok"
