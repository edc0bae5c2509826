#!/usr/bin/env python3
"""compare_results.py A.json B.json [REL]: every number of two results.json files, value by value.

Numbers must agree to REL relative (default 1e-7) of the larger magnitude; strings, booleans,
nulls and the shape must be equal. Prints each difference (path, a, b, relative) and the largest
relative difference seen; exits 1 when one is over REL or the shapes differ."""
import json
import math
import sys


def main():
    a = json.load(open(sys.argv[1]))
    b = json.load(open(sys.argv[2]))
    tol = float(sys.argv[3]) if len(sys.argv) > 3 else 1e-7
    bad = []
    worst = [0.0, ""]
    count = [0]

    def walk(x, y, path):
        if isinstance(x, dict) and isinstance(y, dict):
            if list(x.keys()) != list(y.keys()):
                bad.append((path, "keys", sorted(set(x) ^ set(y))))
            for k in x:
                if k in y:
                    walk(x[k], y[k], path + "/" + k)
        elif isinstance(x, list) and isinstance(y, list):
            if len(x) != len(y):
                bad.append((path, "length", (len(x), len(y))))
            for i, (u, v) in enumerate(zip(x, y)):
                walk(u, v, "%s[%d]" % (path, i))
        elif isinstance(x, bool) or isinstance(y, bool) or x is None or y is None:
            if x != y:
                bad.append((path, x, y))
        elif isinstance(x, (int, float)) and isinstance(y, (int, float)):
            count[0] += 1
            if x == y or (math.isnan(x) and math.isnan(y)):
                return
            rel = abs(x - y) / max(abs(x), abs(y))
            if rel > worst[0]:
                worst[0], worst[1] = rel, path
            if rel > tol:
                bad.append((path, x, y, rel))
        elif x != y:
            if path not in ("/software",) and not path.startswith("/software/"):
                bad.append((path, x, y))

    walk(a, b, "")
    for d in bad:
        print("DIFF", *d)
    print("%d numbers; largest relative difference %.3g at %s; %d over %g" %
          (count[0], worst[0], worst[1] or "-", len(bad), tol))
    sys.exit(1 if bad else 0)


main()
