//! Profiling helper: a scene's interreflection solved, then its last grid's indirect light
//! gathered on the checked lattice (`Solution::gather_grid_interpolated`), timed, and its
//! error against the point gather at every K-th point (relative to the local value and to
//! the grid's mean), with the share of the sampled points that were gathered exactly.
//!     cargo run --release -p illum --example prof_gather -- SCENE.toml [K] [--no-check]
use illum::illuminance::Receivers;
use illum::progress::Silent;
use std::time::Instant;

fn cpu_s() -> f64 {
    let stat = std::fs::read_to_string("/proc/self/stat").unwrap_or_default();
    let f: Vec<&str> = stat
        .rsplit(')')
        .next()
        .unwrap_or("")
        .split_whitespace()
        .collect();
    let tick = |k: usize| f.get(k).and_then(|s| s.parse::<f64>().ok()).unwrap_or(0.0);
    (tick(11) + tick(12)) / 100.0
}

fn main() {
    let mut a = std::env::args().skip(1);
    let path = a.next().expect("scene path");
    let k: usize = a.next().map(|s| s.parse().unwrap()).unwrap_or(997);
    let check = !std::env::args().any(|s| s == "--no-check");
    let scene = illum::scene::load(std::path::Path::new(&path)).unwrap();
    let (t0, c0) = (Instant::now(), cpu_s());
    let prepared = illum::calc::prepare(&scene, &Default::default()).unwrap();
    let sol = prepared.solution().expect("interreflection");
    let occ = prepared.occluders().expect("occluders");
    let grid = scene.grids.last().expect("a grid");
    let (t1, c1) = (Instant::now(), cpu_s());
    println!(
        "prepare: {:.2} s wall, {:.2} CPU-s; {} patches; grid {} x {}",
        (t1 - t0).as_secs_f64(),
        c1 - c0,
        sol.patches.len(),
        grid.n1,
        grid.n2
    );
    let fine = sol
        .gather_grid_interpolated(grid, occ, &Silent)
        .unwrap()
        .expect("interpolated");
    let (t2, c2) = (Instant::now(), cpu_s());
    println!(
        "interpolated gather: {:.2} s wall, {:.2} CPU-s",
        (t2 - t1).as_secs_f64(),
        c2 - c1
    );
    if !check {
        return;
    }
    let picks: Vec<usize> = (0..grid.len()).step_by(k).collect();
    let receivers: Vec<illum::illuminance::Receiver> = picks
        .iter()
        .map(|&q| illum::illuminance::Receiver {
            position: grid.point(q % grid.n1, q / grid.n1),
            normal: grid.normal(),
        })
        .collect();
    let exact = prepared
        .evaluate(Receivers::List(&receivers), &Silent)
        .unwrap()
        .indirect
        .unwrap();
    let mean = fine.iter().sum::<f64>() / fine.len() as f64;
    let same = picks
        .iter()
        .zip(&exact)
        .filter(|(&q, e)| fine[q] == **e)
        .count();
    let stats = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        let m = v.iter().sum::<f64>() / v.len() as f64;
        let p99 = v[(v.len() * 99 / 100).min(v.len() - 1)];
        (m, p99, *v.last().unwrap())
    };
    let of_mean = stats(
        picks
            .iter()
            .zip(&exact)
            .map(|(&q, e)| (fine[q] - e).abs() / mean)
            .collect(),
    );
    let local: Vec<f64> = picks
        .iter()
        .zip(&exact)
        .filter(|(_, e)| **e > 1e-3 * mean)
        .map(|(&q, e)| (fine[q] - e).abs() / e)
        .collect();
    let worst_at = picks
        .iter()
        .zip(&exact)
        .filter(|(_, e)| **e > 1e-3 * mean)
        .max_by(|a, b| {
            ((fine[*a.0] - a.1).abs() / a.1).total_cmp(&((fine[*b.0] - b.1).abs() / b.1))
        })
        .map(|(&q, e)| (grid.point(q % grid.n1, q / grid.n1), fine[q], *e));
    let of_local = stats(local);
    println!(
        "{} samples, {} exact ({:.1} %); mean indirect {mean:.2} lx",
        picks.len(),
        same,
        100.0 * same as f64 / picks.len() as f64
    );
    println!(
        "error / grid mean: mean {:.3e} p99 {:.3e} worst {:.3e}",
        of_mean.0, of_mean.1, of_mean.2
    );
    println!(
        "error / local value: mean {:.3e} p99 {:.3e} worst {:.3e} at {:?}",
        of_local.0, of_local.1, of_local.2, worst_at
    );
}
