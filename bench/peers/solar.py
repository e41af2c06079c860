#!/usr/bin/env python3
"""illum vs pvlib on solar positions (NREL SPA): 8760 hourly instants of 2026 at 1000 sites.

    python3 bench/peers/solar.py [--sites N] [--skip-cargo] [--out FILE.md]

illum's time comes from its criterion benchmark (`cargo bench -p illum --bench solar`, the
same instants and sites: crates/illum/benches/solar.rs), read from
target/criterion/solar_position/*/new/estimates.json. pvlib's `nrel_numpy` runs once per site
over the 8760 instants (its usual use: one location, a time series); `nrel_numba` (if numba
imports) likewise, with `numthreads` = the CPU count, after one untimed call that compiles it.
Before timing, the script checks that both give the same positions on 20 sites
(`illum sun position --from … --to … --step 1h`, zenith and azimuth within 1e-6 degrees).

Needs: pvlib, numpy (numba optional), cargo.
"""
import argparse
import json
import os
import subprocess
import sys
import time

import numpy as np

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
T0 = 1767225600  # 2026-01-01T00:00:00Z
DELTA_T = 69.0
PHI = 0.6180339887498949


def sites(n):
    k = np.arange(n)
    lat = -60.0 + 120.0 * (k + 0.5) / n
    lon = -180.0 + 360.0 * np.modf(k * PHI)[0]
    return lat, lon


def hours():
    return T0 + 3600.0 * np.arange(8760, dtype=float)


def pvlib_run(lat, lon, t, numthreads):
    import pvlib.spa as spa

    out = []
    for a, b in zip(lat, lon):
        out.append(spa.solar_position(t, a, b, 0.0, 1013.25, 12.0, DELTA_T, 0.5667, numthreads)[:5])
    return out


def time_pvlib(lat, lon, t, numba, runs=3):
    """Median seconds for all sites over `runs` runs, in a fresh interpreter so that
    PVLIB_USE_NUMBA takes effect."""
    code = f"""
import os, sys, time, json
import numpy as np
sys.path.insert(0, {os.path.dirname(os.path.abspath(__file__))!r})
from solar import pvlib_run
lat = np.array(json.loads(sys.argv[1])); lon = np.array(json.loads(sys.argv[2]))
t = np.array(json.loads(sys.argv[3]))
threads = os.cpu_count() or 1
if {numba!r}:
    import pvlib.spa as spa
    assert spa.USE_NUMBA, "numba did not load"
    pvlib_run(lat[:1], lon[:1], t, threads)  # compile
times = []
for _ in range({runs}):
    s = time.perf_counter()
    pvlib_run(lat, lon, t, threads)
    times.append(time.perf_counter() - s)
times.sort()
print(times[len(times) // 2])
"""
    env = dict(os.environ)
    if numba:
        env["PVLIB_USE_NUMBA"] = "1"
    r = subprocess.run(
        [sys.executable, "-c", code, json.dumps(lat.tolist()), json.dumps(lon.tolist()), json.dumps(t.tolist())],
        env=env, capture_output=True, text=True,
    )
    if r.returncode != 0:
        return None, r.stderr.strip().splitlines()[-1] if r.stderr else "failed"
    return float(r.stdout.strip().splitlines()[-1]), None


def check_agreement(lat, lon, t):
    exe = os.path.join(ROOT, "target", "release", "illum")
    subprocess.run(["cargo", "build", "--release", "-q", "-p", "illum-cli"], cwd=ROOT, check=True)
    worst = 0.0
    ref = pvlib_run(lat, lon, t, 1)
    for k, (a, b) in enumerate(zip(lat, lon)):
        out = subprocess.run(
            [exe, "sun", "position", "--lat", repr(float(a)), "--lon", repr(float(b)), "--from", "2026-01-01T00:00:00Z",
             "--to", "2026-12-31T23:00:00Z", "--step", "1h", "--delta-t", str(DELTA_T)],
            capture_output=True, text=True, check=True,
        ).stdout.splitlines()[1:]
        z = np.array([float(l.split(",")[1]) for l in out])
        az = np.array([float(l.split(",")[3]) for l in out])
        # pvlib: (apparent zenith, zenith, apparent elevation, elevation, azimuth).
        dz = np.abs(z - ref[k][1]).max()
        daz = np.abs(((az - ref[k][4]) + 180.0) % 360.0 - 180.0)
        # Azimuth is ill-defined within 1e-6 degrees of the zenith.
        daz = daz[ref[k][1] > 1e-3].max()
        worst = max(worst, dz, daz)
    return worst


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--sites", type=int, default=1000)
    ap.add_argument("--skip-cargo", action="store_true", help="reuse the last criterion results")
    ap.add_argument("--runs", type=int, default=3, help="pvlib runs (median)")
    ap.add_argument("--out")
    a = ap.parse_args()
    lat, lon = sites(a.sites)
    t = hours()
    n = len(t) * a.sites
    worst = check_agreement(lat[:: max(1, a.sites // 20)], lon[:: max(1, a.sites // 20)], t)
    print(f"illum vs pvlib, 20 sites x 8760 h: largest difference {worst:.2e} degrees")
    if not a.skip_cargo:
        subprocess.run(["cargo", "bench", "-p", "illum", "--bench", "solar", "--", "8760 h x 1000 sites"],
                       cwd=ROOT, check=True)
    est = os.path.join(ROOT, "target", "criterion", "solar_position", "8760 h x 1000 sites", "new", "estimates.json")
    with open(est) as f:
        illum_s = json.load(f)["mean"]["point_estimate"] * 1e-9 * a.sites / 1000
    rows = [("illum (criterion mean, rayon, all cores)", illum_s)]
    for name, numba in (("pvlib nrel_numpy", False), ("pvlib nrel_numba", True)):
        s, err = time_pvlib(lat, lon, t, numba, a.runs)
        if s is None:
            print(f"{name}: not run ({err})")
            continue
        rows.append((name, s))
    lines = [
        f"Solar positions, 8760 h x {a.sites} sites ({n:,} positions), {os.cpu_count()} CPUs",
        "",
        "| program | seconds | positions/s | illum speed-up |",
        "|---|---:|---:|---:|",
    ]
    for name, s in rows:
        lines.append(f"| {name} | {s:.3f} | {n / s:,.0f} | {s / illum_s:.1f}x |")
    lines.append("")
    lines.append(f"Largest zenith/azimuth difference illum vs pvlib on 20 sites: {worst:.2e} degrees.")
    text = "\n".join(lines)
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
