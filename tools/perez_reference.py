#!/usr/bin/env python3
"""Writes crates/illum/tests/fixtures/perez_gendaylit.csv: Perez (1993) sky parameters from
Radiance's gendaylit (pyradiance's wheel) for a spread of dates, times and direct/diffuse
irradiances covering the eight clearness bins. Columns: epsilon, delta (as gendaylit
computed them), the sun direction (x east, y north, z up) and gendaylit's coefficients
a b c d e. The test compares illum's relative sky luminance for the same epsilon, delta and
sun with the Perez formula evaluated from these coefficients.

    python3 tools/perez_reference.py
"""
import os
import subprocess

import pyradiance

BIN = os.path.join(os.path.dirname(pyradiance.__file__), "bin")
ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
CASES = [
    # month, day, hour, direct normal W/m2, diffuse horizontal W/m2
    (6, 21, 12, 0, 250), (6, 21, 9, 40, 300), (3, 21, 10, 150, 280), (9, 21, 15, 300, 220),
    (12, 21, 12, 450, 150), (6, 21, 12, 600, 120), (4, 15, 8, 700, 90), (7, 1, 17, 650, 80),
    (6, 21, 12, 850, 90), (10, 1, 11, 900, 60), (1, 15, 13, 500, 200), (8, 10, 14, 800, 70),
]


def main():
    rows = ["epsilon,delta,sun_x,sun_y,sun_z,a,b,c,d,e"]
    for m, d, h, dni, dhi in CASES:
        out = subprocess.run([os.path.join(BIN, "gendaylit"), str(m), str(d), str(h), "-a", "40",
                              "-o", "-105", "-m", "-105", "-W", str(dni), str(dhi)],
                             capture_output=True, text=True, check=True).stdout
        eps = delta = None
        for line in out.splitlines():
            if line.startswith("# epsilon"):
                eps, delta = (float(x) for x in line.split(":")[1].split()[:2])
        toks = out.split("skybright perezlum.cal")[1].split()
        # "0" then "10", then diffnorm, ground, a, b, c, d, e, sun x, y, z
        vals = [float(x) for x in toks[2:12]]
        a, b, c, dd, e = vals[2:7]
        sx, sy, sz = vals[7:10]
        rows.append(",".join(repr(v) for v in (eps, delta, sx, sy, sz, a, b, c, dd, e)))
    path = os.path.join(ROOT, "crates", "illum", "tests", "fixtures", "perez_gendaylit.csv")
    open(path, "w").write("\n".join(rows) + "\n")
    print(f"wrote {path}: {len(rows) - 1} skies")


if __name__ == "__main__":
    main()
