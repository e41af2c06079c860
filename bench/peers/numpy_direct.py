#!/usr/bin/env python3
"""illum vs a vectorised numpy implementation (what a Python user would write) on the
direct-points workload: bench/scenes/hall16.toml, 16 goniometric downlights
(examples/downlight.ies) over a 1000 x 1000 floor grid.

    python3 bench/peers/numpy_direct.py [--n N] [--runs R] [--out FILE.md]

numpy: parse the IES file, fold C by the file's quadrant symmetry, bilinear interpolation in
(C, gamma) on the file's angles, E = I cos(theta) / r^2 summed over the luminaires, one
luminaire at a time over all points (float64). Timed in-process (compute only: no start-up,
no parsing); illum is timed end to end (`illum calc … --json FILE`: start-up, scene and IES
parsing, computing, writing 10^6 values as JSON), so the ratio is conservative for illum.
Runs alternate (illum, numpy, illum, numpy, …) after one warm-up each; medians.
"""
import argparse
import json
import os
import statistics
import subprocess
import tempfile
import time
import tomllib

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def read_ies(path):
    """A minimal LM-63 reader for type C, TILT=NONE files (enough for the bundled file)."""
    lines = open(path).read().splitlines()
    k = next(i for i, l in enumerate(lines) if l.startswith("TILT="))
    nums = " ".join(lines[k + 1:]).split()
    vals = [float(x) for x in nums]
    n_lamps, lumens, mult, n_v, n_h, ptype = vals[0], vals[1], vals[2], int(vals[3]), int(vals[4]), int(vals[5])
    assert ptype == 1, "type C only"
    pos = 10 + 3  # ten fields, then ballast factor, file generation, input watts
    v = np.array(vals[pos:pos + n_v])
    pos += n_v
    h = np.array(vals[pos:pos + n_h])
    pos += n_h
    cd = np.array(vals[pos:pos + n_v * n_h]).reshape(n_h, n_v) * mult
    return h, v, cd


def fold(c, h):
    c = np.mod(c, 360.0)
    if h[-1] == 90.0:  # quadrant symmetry
        c = np.where(c > 180.0, 360.0 - c, c)
        c = np.where(c > 90.0, 180.0 - c, c)
    elif h[-1] == 180.0:  # bilateral
        c = np.where(c > 180.0, 360.0 - c, c)
    elif len(h) == 1:
        c = np.zeros_like(c)
    return c


def bilinear(h, v, cd, c, g):
    """Bilinear interpolation of cd[h, v] at (c, g) degrees; 0 beyond the last gamma."""
    out = np.zeros_like(g)
    inside = g <= v[-1]
    c, g = c[inside], g[inside]
    if len(h) > 1:
        i = np.clip(np.searchsorted(h, c, side="right") - 1, 0, len(h) - 2)
        tc = (c - h[i]) / (h[i + 1] - h[i])
    else:
        i = np.zeros(len(c), int)
        tc = np.zeros(len(c))
    j = np.clip(np.searchsorted(v, g, side="right") - 1, 0, len(v) - 2)
    tg = (g - v[j]) / (v[j + 1] - v[j])
    i1 = np.minimum(i + 1, len(h) - 1)
    a = cd[i, j] * (1 - tg) + cd[i, j + 1] * tg
    b = cd[i1, j] * (1 - tg) + cd[i1, j + 1] * tg
    out[inside] = a * (1 - tc) + b * tc
    return out


def numpy_grid(scene_path):
    sc = tomllib.load(open(scene_path, "rb"))
    g = sc["grid"][0]
    n1, n2 = g["points"]
    c0, e1, e2 = (np.array(g[k], float) for k in ("corner", "edge1", "edge2"))
    i = (np.arange(n1) + 0.5) / n1
    j = (np.arange(n2) + 0.5) / n2
    pts = (c0 + i[None, :, None] * e1 + j[:, None, None] * e2).reshape(-1, 3)
    cache = {}
    lights = []
    for l in sc["light"]:
        f = os.path.normpath(os.path.join(os.path.dirname(scene_path), l["file"]))
        if f not in cache:
            cache[f] = read_ies(f)
        lights.append((np.array(l["position"], float), cache[f]))
    t0 = time.perf_counter()
    e = np.zeros(len(pts))
    for pos, (h, v, cd) in lights:
        d = pts - pos  # from the luminaire to the receiver; aimed down, C0 along +x
        r2 = np.einsum("ij,ij->i", d, d)
        r = np.sqrt(r2)
        gamma = np.degrees(np.arccos(np.clip(-d[:, 2] / r, -1.0, 1.0)))
        c = np.degrees(np.arctan2(d[:, 1], d[:, 0]))
        inten = bilinear(h, v, cd, fold(c, h), gamma)
        cos_r = np.maximum(-d[:, 2] / r, 0.0)  # receivers face up
        e += inten * cos_r / r2
    return e, time.perf_counter() - t0


def run_illum(exe, scene_path, out):
    t0 = time.perf_counter()
    subprocess.run([exe, "calc", scene_path, "--quiet", "--json", out, "--force"], check=True,
                   capture_output=True)
    dt = time.perf_counter() - t0
    return np.array(json.load(open(out))["grids"][0]["values"]), dt


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=1000)
    ap.add_argument("--runs", type=int, default=5)
    ap.add_argument("--out")
    a = ap.parse_args()
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "illum-cli"], cwd=ROOT, check=True)
    exe = os.path.join(ROOT, "target", "release", "illum")
    src = os.path.join(ROOT, "bench", "scenes", "hall16.toml")
    scene = os.path.join(os.path.dirname(src), f".numpy_{a.n}_hall16.toml")
    open(scene, "w").write(open(src).read().replace("points = [1000, 1000]", f"points = [{a.n}, {a.n}]"))
    try:
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "illum.json")
            run_illum(exe, scene, out)
            numpy_grid(scene)
            ti, tn = [], []
            for _ in range(a.runs):
                ill, dt = run_illum(exe, scene, out)
                ti.append(dt)
                ref, dt = numpy_grid(scene)
                tn.append(dt)
    finally:
        os.remove(scene)
    lit = ref > 1e-6 * ref.max()
    rel = np.abs(ill[lit] - ref[lit]) / ref[lit]
    n = a.n * a.n
    mi, mn = statistics.median(ti), statistics.median(tn)
    text = "\n".join([
        f"direct-points: hall16 (16 IES downlights), {a.n} x {a.n} grid, {os.cpu_count()} CPUs,"
        f" median of {a.runs} alternating runs",
        "",
        "| program | seconds | points/s | luminaire-point evaluations/s | ratio (numpy / illum) |",
        "| --- | ---: | ---: | ---: | ---: |",
        f"| illum calc (end to end, all cores) | {mi:.3f} | {n / mi:,.0f} | {16 * n / mi:,.0f} | 1 |",
        f"| numpy, vectorised (compute only, 1 core) | {mn:.3f} | {n / mn:,.0f} | {16 * n / mn:,.0f} | {mn / mi:.1f}x |",
        "",
        f"Agreement illum vs numpy where lit: max relative difference {rel.max():.1e}, mean {rel.mean():.1e}.",
    ])
    print(text)
    if a.out:
        open(a.out, "w").write(text + "\n")


if __name__ == "__main__":
    main()
