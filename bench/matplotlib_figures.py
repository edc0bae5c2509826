#!/usr/bin/python3
"""matplotlib_figures.py: the matplotlib side of bench/report.sh.

Draws one figure per CSV of a finished stv report (out/data/figNN-*.csv):
the same data, the same pixel size, title, axis labels, legend and grid, so
the time to draw and save 41 figures is measured like for like. Figures that
stv draws as bars or a schematic are drawn here as lines of the same data
(a similar amount of ink). Prints the wall time in ms."""
import csv
import os
import sys
import time

t0 = time.perf_counter()
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

def main():
    data, out, width, height = sys.argv[1], sys.argv[2], int(sys.argv[3]), int(sys.argv[4])
    os.makedirs(out, exist_ok=True)
    dpi = min(width / 8, height / 5)
    for name in sorted(os.listdir(data)):
        with open(os.path.join(data, name), newline="", encoding="utf-8") as fh:
            rows = list(csv.reader(fh))
        header, body = rows[0], rows[1:]
        cols = list(zip(*body)) if body else []
        def num(s):
            try:
                return float(s)
            except ValueError:
                return float("nan")
        fig, ax = plt.subplots(figsize=(width / dpi, height / dpi), dpi=dpi)
        if cols:
            x = [num(v) for v in cols[0]]
            for h, c in zip(header[1:], cols[1:]):
                ax.plot(x, [num(v) for v in c], label=h, linewidth=1.5)
        ax.set_title(name[:-4])
        ax.set_xlabel(header[0])
        ax.set_ylabel(header[1] if len(header) > 1 else "")
        ax.grid(True, alpha=0.3)
        if len(header) > 1:
            ax.legend(fontsize=7, loc="best")
        fig.savefig(os.path.join(out, name[:-4] + ".png"), dpi=dpi)
        plt.close(fig)
    print(f"{(time.perf_counter() - t0) * 1000:.1f}")

main()
