#!/usr/bin/env python3
"""The direct kernel's throughput against this CPU's peak: criterion's hall16 benchmark
(16 goniometric luminaires over a 1000 x 1000 grid, `cargo bench -p illum --bench
illuminance -- hall16`) as luminaire-point evaluations per second, the flops that implies,
and the fraction of the f64 peak.

    python3 bench/peers/kernel_peak.py [--skip-cargo] [--flops-per-eval F] [--out FILE.md]

Assumptions, stated in the output: about 100 flops per luminaire-point evaluation (the
direction and distance, C and gamma by polynomial atan2/acos, the bilinear table lookup,
cos(theta)/r^2); peak = cores x clock (cpu MHz of /proc/cpuinfo) x 8 doubles per AVX-512
vector x 2 FMA units x 2 flops per FMA.
"""
import argparse
import json
import os
import subprocess

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--skip-cargo", action="store_true")
    ap.add_argument("--flops-per-eval", type=float, default=100.0)
    ap.add_argument("--out")
    a = ap.parse_args()
    if not a.skip_cargo:
        subprocess.run(["cargo", "bench", "-p", "illum", "--bench", "illuminance", "--", "hall16"],
                       cwd=ROOT, check=True, capture_output=True)
    est = os.path.join(ROOT, "target", "criterion", "grid_1000x1000", "hall16", "new", "estimates.json")
    with open(est) as f:
        seconds = json.load(f)["mean"]["point_estimate"] * 1e-9
    evals = 16 * 1000 * 1000 / seconds
    mhz = max(float(l.split(":")[1]) for l in open("/proc/cpuinfo") if l.startswith("cpu MHz"))
    cores = os.cpu_count() or 1
    peak = cores * mhz * 1e6 * 8 * 2 * 2
    ceiling_pts = peak / (16 * a.flops_per_eval)
    flops = evals * a.flops_per_eval
    text = "\n".join([
        f"Direct kernel (criterion hall16, mean {seconds * 1e3:.1f} ms): {evals:,.0f} luminaire-point"
        f" evaluations/s = {evals / 16:,.0f} points/s with 16 luminaires.",
        "",
        f"At {a.flops_per_eval:.0f} flops per evaluation that is {flops / 1e9:.1f} GFLOP/s; the assumed peak,"
        f" {cores} cores x {mhz:.0f} MHz x 8 (AVX-512 f64) x 2 FMA units x 2, is {peak / 1e9:.0f} GFLOP/s:"
        f" **{100 * flops / peak:.1f} % of peak** (ceiling {ceiling_pts:,.0f} points/s; goal 10 %).",
    ])
    print(text)
    if a.out:
        open(a.out, "w").write(text + "\n")


if __name__ == "__main__":
    main()
