#!/usr/bin/python3
"""e2e_check.py: checks a finished report folder: figures, CSVs, results.json, HTML references.

Usage: e2e_check.py DIR WIDTH HEIGHT   (exit 1 with a message per problem)
Run with Debian's /usr/bin/python3 (it has python3-pil)."""
import csv
import json
import os
import re
import sys

from PIL import Image

def main():
    out, width, height = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    problems = []
    figs = sorted(f for f in os.listdir(os.path.join(out, "figures")) if f.endswith(".png"))
    numbers = sorted(int(re.match(r"fig(\d\d)-", f).group(1)) for f in figs)
    if numbers[:41] != list(range(1, 42)):
        problems.append(f"figures are not fig01..fig41: {numbers}")
    html = open(os.path.join(out, "report.html"), encoding="utf-8").read()
    for f in figs:
        img = Image.open(os.path.join(out, "figures", f))
        if img.size != (width, height):
            problems.append(f"{f}: size {img.size}, expected {(width, height)}")
        info = img.info
        for key in ("Title", "Software", "Source"):
            if key not in info:
                problems.append(f"{f}: PNG text chunk {key} missing")
        rgb = img.convert("RGB")
        small = rgb.resize((200, 125))
        colours = small.getcolors(200 * 125) or []
        ink = sum(n for n, c in colours if sum(c) < 600)
        if len(colours) < 20 or ink < 0.01 * 200 * 125:
            problems.append(f"{f}: looks empty ({len(colours)} colours, {ink} ink pixels)")
        if f"figures/{f}" not in html:
            problems.append(f"report.html does not reference figures/{f}")
        base = f[:-4]
        path = os.path.join(out, "data", base + ".csv")
        if not os.path.exists(path):
            problems.append(f"{base}.csv missing")
            continue
        with open(path, newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        if len(rows) < 2:
            problems.append(f"{base}.csv: fewer than 2 rows")
            continue
        header = rows[0]
        if not all("[" in h and "]" in h for h in header):
            problems.append(f"{base}.csv: header without units: {header}")
        for i, r in enumerate(rows[1:], 2):
            if len(r) != len(header):
                problems.append(f"{base}.csv:{i}: {len(r)} fields, header has {len(header)}")
                break
    results = json.load(open(os.path.join(out, "results.json")))
    for key in ("poles", "natural_frequencies_rad_s", "damping_ratios", "shape_ratios", "peaks",
                "sweeps", "sensitivities", "config"):
        if key not in results:
            problems.append(f"results.json: no '{key}'")
    for p in problems:
        print("e2e_check:", p)
    print(f"e2e_check: {len(figs)} figures checked, {len(problems)} problems")
    return 1 if problems else 0

if __name__ == "__main__":
    sys.exit(main())
