#!/usr/bin/env python3
"""The direct kernel's throughput against this CPU's measured f64 peak.

    python3 bench/peers/kernel_peak.py [--criterion] [--runs N] [--flops-per-eval F] [--out FILE.md]
        [--illum-bin BIN]

The peak is measured, not assumed: bench/peers/fma_peak.c (independent chains of fused
multiply-adds on the widest vectors -march=native gives, one thread per core) is compiled
with the system's C compiler and run; each thread's rate per second of its own CPU time is the
per-core peak, times the cores the machine peak. The kernel is hall16 (16 goniometric
luminaires over a 1000 x 1000 grid): by default `illum calc bench/scenes/hall16.toml` with the
release binary ROOT/target/release/illum, or `--illum-bin BIN` (e.g. a baseline's, side by side;
end to end, parsing and statistics included), as luminaire-point evaluations
per CPU-second of the process (the best of --runs), which like the peak does not depend on
what else the machine runs; --criterion reads criterion's wall-clock mean instead (`cargo
bench -p illum --bench illuminance -- hall16`, all cores; meaningful on an idle machine only).
The flops per evaluation are an assumption, stated in the output (about 100: the direction and
distance, C and gamma by polynomial atan2, the bilinear table lookup, cos(theta)/r^2; counted
by hand in the kernel of crates/illum/src/light/luminaire.rs: about 124 per receiver that is
computed). The kernel skips blocks of 32 receivers outside a luminaire's lit cone, so the
output also gives the share of luminaire-receiver pairs computed (the same block test,
replayed here with numpy for hall16's grid and its luminaires' 70 degree cone) and the flop
rate over those alone.
"""
import argparse
import json
import os
import resource
import subprocess
import tempfile

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
EVALS = 16 * 1000 * 1000


def measured_peak():
    """(threads, lanes, per-core GFLOP/s by thread CPU time, all-thread GFLOP/s by wall time)."""
    with tempfile.TemporaryDirectory() as d:
        exe = os.path.join(d, "fma_peak")
        src = os.path.join(ROOT, "bench", "peers", "fma_peak.c")
        subprocess.run(["cc", "-O2", "-march=native", "-fopenmp", src, "-o", exe], check=True)
        env = dict(os.environ, OMP_NUM_THREADS=str(os.cpu_count() or 1))
        out = subprocess.run([exe], check=True, capture_output=True, text=True, env=env).stdout.split()
    return int(out[0]), int(out[1]), float(out[3]), float(out[2])


def kernel_cpu_seconds(runs, exe):
    """The least CPU time (user + system, s) of `exe calc hall16.toml` over `runs` runs."""
    scene = os.path.join(ROOT, "bench", "scenes", "hall16.toml")
    best = float("inf")
    for _ in range(runs):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        subprocess.run([exe, "calc", scene], check=True, capture_output=True)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
        best = min(best, cpu)
    return best


def hall16_computed_fraction(block=32, cutoff_deg=70.0, height=4.0, n=1000, size=20.0):
    """The share of hall16's luminaire-receiver pairs in blocks the kernel computes: a block
    (32 receivers of a grid row) is skipped when its bounding sphere lies wholly outside the
    cone gamma <= cutoff (examples/downlight.ies is zero from 70 degrees) plus 1e-6 rad."""
    import numpy as np

    x = (np.arange(n) + 0.5) / n * size
    starts = np.arange(0, n, block)
    lo, hi = x[starts], x[np.minimum(starts + block, n) - 1]
    centre, radius = 0.5 * (lo + hi), 0.5 * (hi - lo)
    count = np.minimum(starts + block, n) - starts
    computed = 0
    for lx in (2.5, 7.5, 12.5, 17.5):
        for ly in (2.5, 7.5, 12.5, 17.5):
            dy = x[:, None] - ly
            horizontal = np.hypot(centre[None, :] - lx, dy)
            dist = np.hypot(horizontal, height)
            gamma = np.arctan2(horizontal, height)
            half = np.arcsin(np.minimum(radius[None, :] / dist, 1.0))
            keep = gamma - half <= np.radians(cutoff_deg) + 1e-6
            computed += (keep * count[None, :]).sum()
    return computed / (16 * n * n)


def criterion_seconds():
    subprocess.run(["cargo", "bench", "-p", "illum", "--bench", "illuminance", "--", "hall16"],
                   cwd=ROOT, check=True, capture_output=True)
    est = os.path.join(ROOT, "target", "criterion", "grid_1000x1000", "hall16", "new", "estimates.json")
    with open(est) as f:
        return json.load(f)["mean"]["point_estimate"] * 1e-9


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--criterion", action="store_true")
    ap.add_argument("--runs", type=int, default=3)
    ap.add_argument("--flops-per-eval", type=float, default=100.0)
    ap.add_argument("--out")
    ap.add_argument("--illum-bin", metavar="BIN",
                    default=os.path.join(ROOT, "target", "release", "illum"),
                    help="the illum binary to time (default: ROOT/target/release/illum)")
    a = ap.parse_args()
    threads, lanes, core_gflops, wall_gflops = measured_peak()
    cores = os.cpu_count() or 1
    peak = core_gflops * cores
    if a.criterion:
        seconds = criterion_seconds()
        evals = EVALS / seconds
        how = f"criterion hall16, wall-clock mean {seconds * 1e3:.1f} ms on {cores} cores"
    else:
        cpu = kernel_cpu_seconds(a.runs, a.illum_bin)
        evals = EVALS / cpu * cores
        how = (f"`{a.illum_bin} calc bench/scenes/hall16.toml` end to end, {cpu:.3f} CPU-seconds"
               f" (best of {a.runs}), scaled to {cores} cores")
    flops = evals * a.flops_per_eval
    frac = hall16_computed_fraction()
    text = "\n".join([
        f"Measured peak (bench/peers/fma_peak.c, {threads} threads, {lanes} doubles per vector, FMA):"
        f" {core_gflops:.1f} GFLOP/s per core by thread CPU time, {peak:.0f} GFLOP/s for {cores} cores"
        f" (all threads by wall time in this run: {wall_gflops:.1f} GFLOP/s, lower when the machine is shared).",
        "",
        f"Direct kernel ({how}): {evals:,.0f} luminaire-point evaluations/s = {evals / 16:,.0f} points/s"
        f" with 16 luminaires.",
        "",
        f"At an assumed {a.flops_per_eval:.0f} flops per evaluation that is {flops / 1e9:.1f} GFLOP/s:"
        f" **{100 * flops / (peak * 1e9):.1f} % of the measured peak** (ceiling {peak * 1e9 / (16 * a.flops_per_eval):,.0f}"
        f" points/s; goal 10 %).",
        "",
        f"The kernel computes {100 * frac:.1f} % of the luminaire-point pairs (the others lie in"
        f" blocks outside the lit cone, skipped): {evals * frac:,.0f} computed evaluations/s, at"
        f" {a.flops_per_eval:.0f} flops each {evals * frac * a.flops_per_eval / 1e9:.1f} GFLOP/s ="
        f" {100 * evals * frac * a.flops_per_eval / (peak * 1e9):.1f} % of the peak in flops actually executed.",
    ])
    print(text)
    if a.out:
        with open(a.out, "w") as f:
            f.write(text + "\n")


if __name__ == "__main__":
    main()
