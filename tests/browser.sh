# browser.sh: headless Chromium helpers for the end-to-end tests (sourced, not a test).
# Chromium runs as root here, so --no-sandbox; the network flags keep it from
# trying to reach Google on a closed network.

stv_chromium() {
    local profile
    profile=$(mktemp -d)
    timeout 120 chromium --headless --no-sandbox --disable-gpu --disable-quic --no-first-run \
        --disable-background-networking --disable-component-update --disable-sync \
        --user-data-dir="$profile" "$@" 2>/dev/null
    local rc=$?
    rm -rf "$profile"
    return $rc
}

# A copy of a report page with a probe script appended: after the load event
# (all images fetched) it records on <html> how many images loaded, how many
# are not ours (an injected <img>), and whether alert() was called;
# --dump-dom prints the attributes, stv_probe_result reads them back.
stv_probe_page() {
    /usr/bin/python3 - "$1" "$2" <<'PY'
import sys
page = open(sys.argv[1], encoding="utf-8").read()
# The alert spy goes first in <head>, before any content could call alert().
spy = """<script>
window.alert = function () { document.documentElement.setAttribute("data-alert", "called"); };
</script>"""
probe = """<script>
window.addEventListener("load", function () {
  var im = [].slice.call(document.images);
  var ok = im.filter(function (i) { return i.complete && i.naturalWidth > 0; });
  var stray = im.filter(function (i) {
    var s = i.getAttribute("src") || "";
    return s.indexOf("figures/") !== 0 && s.indexOf("data:image/png;base64,") !== 0;
  });
  document.documentElement.setAttribute("data-probe",
    "images=" + im.length + " loaded=" + ok.length + " stray=" + stray.length);
});
</script>"""
assert "</body>" in page and "<head>" in page
page = page.replace("<head>", "<head>" + spy, 1).replace("</body>", probe + "</body>", 1)
open(sys.argv[2], "w", encoding="utf-8").write(page)
PY
}

# The <html> element's attributes after load, e.g. 'data-probe="images=41 loaded=41 stray=0"'.
stv_probe_result() {
    stv_chromium --dump-dom "file://$1" | grep -o '<html[^>]*>' | head -1
}
