#!/usr/bin/env python3
"""Cost growth of `illum annual` with sensors and with surfaces, end to end (the CLI, release).

    python3 bench/peers/annual_growth.py [--scene examples/annual.toml] [--weather FILE.epw]
        [--sensors 100,1000,10000,100000] [--files] [--out FILE.md]

Sensors: the scene's [[grid]] spacing is set so that the grids hold about N points (the
example room's 4 m × 6 m work plane). Surfaces: every four-vertex [[surface]] split into 2 × 2
(4× surfaces, the same geometry), and `max_patch_area` divided by 4 (about 4× patches). Each
row: wall and CPU seconds (user + system, from wait4) and peak resident memory; the exponent
b of cost ∝ N^b between successive rows. The LM-83 shading keys are kept. The runs write
results.json only; with --files the sensor rows also write `--out DIR` (the hourly matrices,
streamed to their .npy files: 2 × 35 MB per 1000 sensors).
"""
import argparse
import math
import os
import shutil
import subprocess
import sys
import tempfile
import time
import tomllib

sys.path.insert(0, os.path.dirname(__file__))
import annual_radiance as ar  # noqa: E402


def with_spacing(text, spacing):
    out, in_grid = [], False
    for line in text.splitlines():
        s = line.strip()
        if s.startswith("["):
            in_grid = s == "[[grid]]"
        if in_grid and s.startswith("spacing"):
            line = f"spacing = {spacing}"
        out.append(line)
    return "\n".join(out) + "\n"


def split_surfaces(text):
    """Every four-vertex [[surface]] as four: its 2 × 2 bilinear pieces (same keys)."""
    doc = tomllib.loads(text)
    head = text.split("[[surface]]")[0]
    out = [head]
    for s in doc.get("surface", []):
        v = s["vertices"]
        if len(v) != 4:
            pieces = [v]
        else:
            lerp = lambda a, b, t: [a[i] + (b[i] - a[i]) * t for i in range(3)]
            def at(u, w):
                return lerp(lerp(v[0], v[1], u), lerp(v[3], v[2], u), w)
            pieces = [[at(u, w), at(u + 0.5, w), at(u + 0.5, w + 0.5), at(u, w + 0.5)] for u in (0, 0.5) for w in (0, 0.5)]
        for k, p in enumerate(pieces):
            keys = [f'name = "{s.get("name", "surface")} {k}"', "vertices = [" + ", ".join("[" + ", ".join(f"{x:.12g}" for x in q) + "]" for q in p) + "]"]
            for key in ("reflectance", "tau"):
                if key in s:
                    keys.append(f"{key} = {s[key]}")
            out.append("[[surface]]\n" + "\n".join(keys) + "\n")
    return "\n".join(out)


def run(cli, scene, weather, tmp, files=False):
    j = os.path.join(tmp, "out.json")
    out = f" --out {os.path.join(tmp, 'files')}" if files else ""
    t, m, cpu = ar.timed_cpu(f"{cli} annual {scene} --weather {weather} --json {j} --force --quiet{out} > /dev/null")
    if files:
        shutil.rmtree(os.path.join(tmp, "files"), ignore_errors=True)
    return t, cpu, m


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default=os.path.join(ar.ROOT, "examples", "annual.toml"))
    ap.add_argument("--weather", default=None)
    ap.add_argument("--sensors", default="100,1000,10000,100000")
    ap.add_argument("--files", action="store_true", help="the sensor rows also write --out DIR (the .npy matrices)")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    cli = ar.illum_cli()
    if not cli:
        raise SystemExit("build the CLI first: cargo build --release -p illum-cli")
    weather = a.weather or ar.default_weather()
    text = open(a.scene).read()
    area = 24.0  # m², the example's work plane
    tmp = tempfile.mkdtemp(prefix="illum-annual-growth-")
    load = os.getloadavg()
    lines = [f"{os.cpu_count()} CPUs, load average at the start {load[0]:.1f}{'; sensor rows with --out (the .npy matrices written)' if a.files else ''}.", "", "| case | sensors | wall (s) | CPU (s) | peak MiB | exponent (CPU) |", "|---|---|---|---|---|---|"]
    last = None
    for n in (int(x) for x in a.sensors.split(",")):
        sp = math.sqrt(area / n)
        p = os.path.join(tmp, f"s{n}.toml")
        open(p, "w").write(with_spacing(text, f"{sp:.6g}"))
        t, cpu, m = run(cli, p, weather, tmp, a.files)
        count = round(4 / sp) * round(6 / sp) + 1
        b = "" if last is None else f"{math.log(cpu / last[1]) / math.log(count / last[0]):.2f}"
        lines.append(f"| sensors | {count} | {t:.2f} | {cpu:.2f} | {m:.0f} | {b} |")
        last = (count, cpu)
    base = with_spacing(text, "0.5")
    cases = [("surfaces 1×", base), ("surfaces 4× (each split 2 × 2)", split_surfaces(base)), ("patches ~4× (max_patch_area / 4)", base.replace("max_patch_area = 0.5", "max_patch_area = 0.125"))]
    for name, body in cases:
        p = os.path.join(tmp, "case.toml")
        open(p, "w").write(body)
        t, cpu, m = run(cli, p, weather, tmp)
        lines.append(f"| {name} | 97 | {t:.2f} | {cpu:.2f} | {m:.0f} | |")
    report = "\n".join(lines) + "\n"
    print(report)
    if a.out:
        open(a.out, "w").write(report)


if __name__ == "__main__":
    main()
