#!/usr/bin/env python3
"""A second exact-sun reference whose sky comes from `gendaylit -y YEAR` instead of
`gendaymtx` (what Radiance's `genskyvec` does; pyradiance does not ship it).

    python3 bench/peers/annual_skyvec.py --cache DIR [--setting high128k]
        [--scene examples/annual.toml] [--weather FILE.epw] [--samples 4]

Radiance's two Perez generators disagree on clear hours (gendaymtx's MF:4 patches 4–8 %
brighter than `gendaylit -y` at the facade, docs/benchmarks.md); the 2-phase reference of
annual_reference.py must use gendaymtx. Here the same cached daylight-coefficient matrices
(annual_reference.py `--exact`, nothing recomputed: a missing matrix is an error) multiply
per daylit hour the sky of `gendaylit M D H -y YEAR -W DNI DHI` (Perez 1990 efficacies at
Radiance's fixed 11 °C dew point, as gendaymtx): its `perezlum.cal` function (`skybright`,
evaluated here in numpy as the .cal file defines it) averaged over each MF:n patch by
`--samples`² stratified directions uniform in solid angle (the patch bounds those of
`reinhartb.cal`, checked by `rcalc -f reinhartb.cal` on every sample direction), the ground
column its A2 (ground brightness); also without the .cal's blend of the sky with the ground's
brightness near the horizon (`-noblend`: the Perez function alone above the horizon). The sun's interreflected part stays that of the 2-phase
reference (`gendaymtx -d` through the full minus the direct-only matrix), the direct sun
the reference's point sun (the .npz's `sun`). Writes
DIR/SETTING-radiometric-N-exact-gendaylit[-noblend].npz (total, sun, hours; gendaylit's
arguments cached in DIR/gendaylit-args-radiometric-HOURS.npy) and prints, on overcast and
clear occupied hours, the ratio of the two skies at every sensor.
"""
import argparse
import os
import subprocess
import sys
import tempfile

import numpy as np

sys.path.insert(0, os.path.dirname(__file__))
import annual_radiance as ar  # noqa: E402
import annual_reference as aref  # noqa: E402

LX = np.array([47.4, 119.9, 11.6])  # rmtxop -c: RGB visible radiance → lx


def tnaz(r):
    return (30, 30, 24, 24, 18, 12, 6)[r]


def patch_samples(mf, s):
    """(directions (P·s², 3), patch index per direction 1..P) of the MF:mf Reinhart patches
    (index 0 is the ground column), `s` × `s` stratified per patch, uniform in solid angle."""
    alpha = np.radians(90.0 / (mf * 7 + 0.5))
    dirs, idx = [], []
    k = 1
    u = (np.arange(s) + 0.5) / s
    for r in range(7 * mf + 1):
        cap = r == 7 * mf
        naz = 1 if cap else mf * tnaz(r // mf)
        z0, z1 = np.sin(r * alpha), (1.0 if cap else np.sin((r + 1) * alpha))
        inc = 2 * np.pi / naz
        for j in range(naz):
            ns = 4 * s if cap else s
            ua = (np.arange(ns) + 0.5) / ns
            a0 = 0.0 if cap else (j - 0.5) * inc
            z = z0 + (z1 - z0) * u
            az = a0 + (2 * np.pi if cap else inc) * ua
            zz, aa = np.meshgrid(z, az, indexing="ij")
            c = np.sqrt(1 - zz**2)
            dirs.append(np.stack([np.sin(aa) * c, np.cos(aa) * c, zz], -1).reshape(-1, 3))
            idx.append(np.full(dirs[-1].shape[0], k))
            k += 1
    return np.concatenate(dirs), np.concatenate(idx)


def check_bins(dirs, idx, mf, tmp, env):
    """Every sample direction falls in its patch by Radiance's own reinhartb.cal."""
    p = os.path.join(tmp, "dirs.txt")
    np.savetxt(p, dirs, fmt="%.9f")
    out = subprocess.run(f"rcalc -f reinhartb.cal -e 'MF:{mf};Dx=$1;Dy=$2;Dz=$3;$1=rbin' {p}", shell=True, capture_output=True, text=True, env=env, check=True).stdout
    rb = np.array(out.split(), dtype=float).astype(int) + 1  # rbin 0 = first sky patch
    bad = (rb != idx).sum()
    if bad:
        raise SystemExit(f"{bad} of {len(idx)} sample directions outside their Reinhart patch")


def skybright(dirs, a, blend=True):
    """perezlum.cal's skybright at unit directions `dirs` for its 10 arguments `a`; `blend`
    false: its Perez part (`intersky`) alone, without the .cal's weighted mean with the
    ground's brightness that darkens the sky near the horizon (76 % sky at 3° altitude)."""
    dz = dirs[:, 2]
    cg = np.clip(dirs @ a[7:10], -1.0, 1.0)
    g = np.arccos(cg)
    dzc = np.where(dz - 0.01 > 0, dz, 0.01)
    inter = a[0] * (1 + a[2] * np.exp(a[3] / dzc)) * (1 + a[4] * np.exp(a[5] * g) + a[6] * cg * cg)
    if not blend:
        return inter
    wa, wb = (dz + 1.01) ** 10, (dz + 1.01) ** -10
    return (wa * inter + wb * a[1]) / (wa + wb)


def gendaylit_args(row, year, site, env):
    """The 10 perezlum.cal arguments of a wea row by gendaylit -y (None: no sky)."""
    m, d, h, dn, df = row
    lat, lon, mer = site
    cmd = ["gendaylit", m, d, h, "-y", str(year), "-a", str(lat), "-o", str(lon), "-m", str(mer), "-W", dn, df]
    out = subprocess.run(cmd, capture_output=True, text=True, env=env).stdout.split("\n")
    try:
        i = out.index("2 skybright perezlum.cal")
    except ValueError:
        return None
    v = out[i + 2].split()
    return np.array([float(x) for x in v[1:11]]) if v and v[0] == "10" else None


def all_args(rows, years, site, env, cache_file):
    """(hours, 10) perezlum.cal arguments per wea row (NaN: no sky), cached in `cache_file`."""
    if os.path.exists(cache_file):
        return np.load(cache_file)
    out = np.full((len(rows), 10), np.nan)
    for h, (row, y) in enumerate(zip(rows, years)):
        if float(row[4]) > 0.0:
            v = gendaylit_args(row, y, site, env)
            if v is not None:
                out[h] = v
    np.save(cache_file, out)
    return out


def sky_matrix(args, dirs, idx, blend):
    """(1 + patches, hours) visible radiance: the ground (A2), then each patch's mean."""
    npatch = idx.max()
    counts = np.bincount(idx, minlength=npatch + 1).astype(float)
    sky = np.zeros((npatch + 1, len(args)))
    for h in np.flatnonzero(~np.isnan(args[:, 0])):
        sky[1:, h] = np.bincount(idx, weights=skybright(dirs, args[h], blend), minlength=npatch + 1)[1:] / counts[1:]
        sky[0, h] = args[h, 1]
    return sky


def read_dc(path, n):
    """rfluxmtx ASCII matrix → (n sensors, columns) in lx per unit visible radiance."""
    lines = open(path).read().split("\n")
    start = next(i for i, l in enumerate(lines) if l == "") + 1
    a = np.array(" ".join(lines[start:]).split(), dtype=float).reshape(n, -1, 3)
    return a @ LX


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--scene", default=os.path.join(ar.ROOT, "examples", "annual.toml"))
    ap.add_argument("--weather", default=None)
    ap.add_argument("--cache", required=True)
    ap.add_argument("--setting", default="high128k")
    ap.add_argument("--samples", type=int, default=4)
    a = ap.parse_args()
    weather = a.weather or ar.default_weather()
    env = ar.radiance_env()
    tmp = tempfile.mkdtemp(prefix="illum-annual-skyvec-")
    scene = ar.scene_with_spacing(a.scene, None, tmp)
    pos, nrm = aref.grid_sensors(scene)
    n = len(pos)
    z = np.load(os.path.join(a.cache, f"{a.setting}-radiometric-{n}-exact.npz"))
    mf = ar.SETTINGS[a.setting]["mf"]
    dc_f = aref.dc_matrix(a.setting, scene, pos, nrm, False, a.cache, tmp, env, cached_only=True)
    dc0_f = aref.dc_matrix(a.setting, scene, pos, nrm, True, a.cache, tmp, env, cached_only=True)
    dirs, idx = patch_samples(mf, a.samples)
    check_bins(dirs, idx, mf, tmp, env)
    wea = os.path.join(tmp, "r.wea")
    rows, years = aref.write_wea(weather, wea, "radiometric", env)
    site = ar.wea_site(wea)
    args = all_args(rows, years, site, env, os.path.join(a.cache, f"gendaylit-args-radiometric-{len(rows)}.npy"))
    dc, dc0 = read_dc(dc_f, n), read_dc(dc0_f, n)
    # The 2-phase reference's interreflected sun (gendaymtx -d, full minus direct-only).
    sun_d = os.path.join(tmp, "sun_d.mtx")
    subprocess.run(f"gendaymtx -of -m {mf} -d {wea} > {sun_d}", shell=True, check=True, env=env, stderr=subprocess.DEVNULL)
    ills = []
    for f in (dc_f, dc0_f):
        ill = os.path.join(tmp, "ill.txt")
        subprocess.run(f"dctimestep {f} {sun_d} | rmtxop -fa -c 47.4 119.9 11.6 - > {ill}", shell=True, check=True, env=env)
        ills.append(ar.read_matrix(ill, n))
    totals = {}
    for blend, suffix in ((True, ""), (False, "-noblend")):
        e_sky = dc @ sky_matrix(args, dirs, idx, blend)
        totals[suffix] = (e_sky, e_sky + ills[0] - ills[1] + z["sun"])
        out = os.path.join(a.cache, f"{a.setting}-radiometric-{n}-exact-gendaylit{suffix}.npz")
        np.savez(out, total=totals[suffix][1], sun=z["sun"], hours=z["hours"], sky=e_sky)
        print(f"-> {out}")
    # The same decomposition with gendaymtx's sky (-s), for the comparison of the two skies.
    sky_s = os.path.join(tmp, "sky_s.mtx")
    subprocess.run(f"gendaymtx -of -m {mf} -s {wea} > {sky_s}", shell=True, check=True, env=env, stderr=subprocess.DEVNULL)
    ill = os.path.join(tmp, "ill_s.txt")
    subprocess.run(f"dctimestep {dc_f} {sky_s} | rmtxop -fa -c 47.4 119.9 11.6 - > {ill}", shell=True, check=True, env=env)
    e_sky_m = ar.read_matrix(ill, n)
    rebuilt = e_sky_m + ills[0] - ills[1] + z["sun"]
    occ = (z["hours"] >= 8.0) & (z["hours"] < 18.0)
    dn = np.array([float(r[3]) for r in rows])
    print("rebuilt gendaymtx reference vs the cached one (annual means): max "
          f"{100 * np.abs(rebuilt[:, occ].mean(1) / z['total'][:, occ].mean(1) - 1).max():.3f} %")
    for suffix, (e_sky, total) in totals.items():
        print(f"gendaylit{suffix or ' (perezlum.cal as it is)'}:")
        for name, sel in (("overcast (DNI < 10 W/m²)", occ & (dn < 10)), ("clear (DNI > 500 W/m²)", occ & (dn > 500)), ("all occupied", occ)):
            r = 100 * (e_sky[:, sel].sum(1) / e_sky_m[:, sel].sum(1) - 1)
            t = 100 * (total[:, sel].mean(1) / z["total"][:, sel].mean(1) - 1)
            print(f"  {name}, {sel.sum()} h: sky gendaylit/gendaymtx − 1 per sensor {r.mean():+.2f} (min {r.min():+.2f}, max {r.max():+.2f}) %; "
                  f"totals {t.mean():+.2f} (min {t.min():+.2f}, max {t.max():+.2f}) %")


if __name__ == "__main__":
    main()
