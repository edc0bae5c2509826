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
# (all images fetched) it writes what loaded and whether any stray <img>
# (an injected one) or alert() ran into the DOM, which --dump-dom prints.
stv_probe_page() {
    local page=$1 probe=$2
    sed 's#</body>#<script>window.alert=function(){document.documentElement.setAttribute("data-alert","1")};window.addEventListener("load",function(){var im=[].slice.call(document.images);var ok=im.filter(function(i){return i.complete\&\&i.naturalWidth>0});var stray=im.filter(function(i){return !/^(figures\/|data:image\/png)/.test(i.getAttribute("src")||"")});document.documentElement.setAttribute("data-probe","images="+im.length+" loaded="+ok.length+" stray="+stray.length)});</script></body>#' \
        "$page" > "$probe"
}
