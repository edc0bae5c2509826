# vector_check.py: checks of the vector figures for test_report_formats.sh.
#   svg FILE W H DPI TITLE  the SVG parses, is W x H px on a page of W/DPI x H/DPI
#                           inches, and holds its text as <text> (TITLE among it)
#   psnr A B MIN            PSNR of two images after a 4 x 4 box average (what the eye
#                           sees at print size; different rasterizers antialias edges
#                           and hint glyphs differently), at least MIN dB
#   phys PNG DPI            the PNG's pHYs chunk says DPI
import struct, sys, xml.etree.ElementTree as ET
from PIL import Image, ImageChops, ImageStat

def svg(path, w, h, dpi, title):
    root = ET.parse(path).getroot()
    ns = "{http://www.w3.org/2000/svg}"
    assert root.tag == ns + "svg", root.tag
    assert root.get("viewBox") == f"0 0 {w} {h}", root.get("viewBox")
    for key, px in (("width", w), ("height", h)):
        v = root.get(key)
        assert v.endswith("pt") and abs(float(v[:-2]) - px * 72 / dpi) < 0.01, (key, v)
    texts = ["".join(t.itertext()) for t in root.iter(ns + "text")]
    assert len(texts) >= 10, f"{len(texts)} text elements"
    assert title in texts, f"{title!r} not among {texts[:5]}"
    # every glyph of a stretch has its own x, as the layout placed it
    for span in root.iter(ns + "tspan"):
        assert len(span.get("x").split()) == len(span.text or ""), span.text
    print(f"{path}: {len(texts)} text elements, page {root.get('width')} x {root.get('height')}")

def psnr(a, b, lo):
    ia, ib = Image.open(a).convert("RGB"), Image.open(b).convert("RGB")
    assert ia.size == ib.size, (ia.size, ib.size)
    ia, ib = ia.reduce(4), ib.reduce(4)
    mse = sum(r * r for r in ImageStat.Stat(ImageChops.difference(ia, ib)).rms) / 3
    db = 99.0 if mse == 0 else 10 * __import__("math").log10(255 ** 2 / mse)
    print(f"{a} vs {b}: {db:.1f} dB (bound {lo} dB)")
    return db >= float(lo)

def phys(path, dpi):
    data = open(path, "rb").read()
    i = data.index(b"pHYs")
    x, y, unit = struct.unpack(">IIB", data[i + 4:i + 13])
    want = round(int(dpi) / 0.0254)
    assert unit == 1 and x == y == want, (x, y, unit, want)
    print(f"{path}: pHYs {x} px/m = {dpi} dpi")

cmd = sys.argv[1]
if cmd == "svg":
    svg(sys.argv[2], int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5]), sys.argv[6])
elif cmd == "psnr":
    sys.exit(0 if psnr(*sys.argv[2:5]) else 1)
elif cmd == "phys":
    phys(sys.argv[2], sys.argv[3])
else:
    sys.exit(f"unknown check {cmd}")
